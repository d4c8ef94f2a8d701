// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The condition `v1-decrease` of `quadcert gain-region`: Theorem 1's V1 decreases along the
/// position error system (7)-(9) of one axis under every acceleration disturbance |d| <= D, for
/// every state of the annulus r <= max(|x̃1|, |x̃2|) <= R and every gain of the box.
///
/// Along x̃1' = x̃2, x̃2' = τ - ẍ^d + d, V1' = V1'_0 + d·∂V1/∂x̃2 with V1'_0 the undisturbed
/// derivative (the proof's closed form), affine in d, so
///   sup_{|d| <= D} V1' = max over d = ±D of V1'                                   (*)
/// exactly, with V1' in the one form position_v1_dot_disturbed_given_q
/// (loops/position_lyapunov.h) that every evaluation here uses. The claim at a point of the box
/// (gains, r) is: (*) < 0 on the whole annulus.
///
/// The claim is monotone in r (a larger r removes states from the annulus), so for a box of
/// gains G the answer is two radii, found by one search over the states (search_thresholds in
/// v1_decrease.cc, v1_decrease_thresholds here):
///  - certified_above: for every gain of G, (*) < 0 at every state of max-norm N in
///    (certified_above, R]. The claim holds for every r > certified_above.
///  - falsified_to: a set of states that, for every gain of G, has (*) >= 0 and N in
///    [falsified_to, R]. The claim fails for every r <= falsified_to.
/// The branch and bound cuts the r range of a box at those radii (Condition::decide_monotone,
/// region.h) and bisects only the gains of the band between them.
///
/// The search runs in the coordinates a = atan s (s = k·x̃1 + l·x̃2) and ξ = x̃2 >= 0 (half the
/// plane: V1 is even and the system odd, so (*) is even in the state). There
/// q = m·a + n·atan(l·ξ) is affine in a and (*) is, for each sign σ of the worst disturbance,
/// a concave quadratic in q, so its bounds over a box are exact in q (v1_dot_sup_bounds); the
/// set where (*) >= 0, a thin sliver along the sliding line in (x̃1, x̃2), is a band of a few
/// hundredths in a. The state x̃1 = (tan a - l·ξ)/k moves with the gains; N is bounded over the
/// box and all of G. Every state of the annulus with x̃2 >= 0 has |s| <= (k + l)·R, so the root
/// box [-A, A] x [0, R], A = atan((k + l)·R) < π/2, covers it. Boxes are taken best-first by
/// the upper bound of N:
///  - a box with (*) < 0 (upper bound) is done; one whose N is > R for every point is dropped;
///  - the first box that is not shown good at the smallest width ends the certification:
///    certified_above is its upper bound of N, and every box not yet shown good has at most
///    that N (best-first order). A box budget ends it the same way, at the queue's top.
///  - a box (or a box's centre point) with (*) >= 0 (lower bound) over the whole of G and
///    N <= R is a witness: falsified_to is the largest lower bound of N among witnesses. The
///    search goes on below certified_above only while a better witness can exist.
/// The smallest widths, the budget and the root depend on the bounds of the gains and on R and
/// D only, never on r, so that the MPFI re-check of a certified part (r from the threshold up)
/// builds the same tree with tighter enclosures and stays within it.
///
/// What a certificate gives (summarize(), v1_ultimate_bound()): with c_r = max V1 on the
/// r-square and c_R = min V1 on the boundary of the R-square, c_r < c_R, every error with
/// V1 < c_R enters every {V1 <= c} with c > c_r in finite time and stays there; the ultimate
/// bound is the sublevel set {V1 <= c_r}, whose extent in |x̃1| (the position error) is
/// larger than r. Both numbers are reported; the annulus radius r is not itself a bound on the
/// position error. c_R is bracketed by a branch and bound (v1_min_on_square_boundary) and its
/// certified lower bound is reported.
///
/// The margin of a certified part (BoxDecision::worst_margin_lo, the report's tightest
/// certificate) is V1DecreaseThresholds::certified_margin_lo: a lower bound of -sup (*) over
/// the part's own annulus (max-norm from the part's smallest r to R) and every gain of the
/// part, i.e. how far the certified part is from a state where V1' = 0 under some |d| <= D.

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "quadcert/certify/condition.h"
#include "quadcert/control/position_law.h"

namespace qc {

/// Condition keys of v1-decrease and their defaults (R and D are fixed values; r may be a box
/// dimension).
inline constexpr const char* kV1DecreaseInnerRadiusKey = "v1_decrease.r";
inline constexpr const char* kV1DecreaseOuterRadiusKey = "v1_decrease.r_outer";
inline constexpr const char* kV1DecreaseDisturbanceKey = "v1_decrease.d_bound_m_s2";

/// Illustrative defaults of the condition's keys (the paper states no disturbance bound):
/// D = 0.25 m/s², the annulus 1 <= max(|x̃1|, |x̃2|) <= 20.
struct V1DecreaseDefaults {
  double inner_radius = 1.0;
  double outer_radius = 20.0;
  double disturbance_bound_m_s2 = 0.25;
};

/// The defaults above by key.
std::map<std::string, double> v1_decrease_defaults();

/// Limits of the inner search over states (per box decided).
struct V1DecreaseSearch {
  /// Smallest search box: width in ξ = x̃2 as a fraction of R, and in a = atan s as a fraction
  /// of the range of a. Near the far end of the set where (*) >= 0 the max-norm moves by
  /// about (l/k)·Δξ + Δa/k, so these keep the gap between the certified and the falsified
  /// radius of a point of gains at about 1e-3 m (R = 20, Table 1), well below the 1/256 of
  /// the presets' r range.
  double min_state_width_fraction = 1.0 / 65536.0;
  double min_atan_width_fraction = 1.0 / 4096.0;
  /// On a box of gains, the smallest search box is also no smaller than what moves the norm by
  /// gain_spread_fraction of the spread the gains give a state of norm spread_reference_norm_m
  /// (N·(Δk/k + Δl/l)). Only the effort depends on these, never the soundness; they depend on
  /// the gains alone, so that a part's re-check builds the same search tree.
  double gain_spread_fraction = 0.25;
  double spread_reference_norm_m = 0.5;
  /// Search boxes evaluated per box decided before stopping; the thresholds found so far stay
  /// sound (the certified radius is then the largest norm of a box not yet shown good).
  long max_state_boxes = 4000;
  /// The certified margin (V1DecreaseThresholds::certified_margin_lo): boxes its refinement
  /// may evaluate per certified part, and the relative gap between its upper bound of sup (*)
  /// and a value of (*) at which it stops. Only the reported margin depends on these.
  long margin_refine_boxes = 1024;
  double margin_relative_tolerance = 0.01;
  /// The refinement's smallest boxes: the search's, divided by this.
  double margin_width_divisor = 16.0;
};

/// The two radii the search gives for a box of gains (see the file comment): for every gain of
/// the box, (*) < 0 at every state of norm N in (certified_above, R], and some state of norm in
/// [falsified_to, R] has (*) >= 0. The claim is certified for r > certified_above and falsified
/// for r <= falsified_to.
struct V1DecreaseThresholds {
  double certified_above = std::numeric_limits<double>::infinity();       ///< -inf: every r
  double falsified_to = -std::numeric_limits<double>::infinity();         ///< -inf: no witness
  double certified_worst_sup = -std::numeric_limits<double>::infinity();  ///< max of (*)'s
                                                                          ///< upper bounds there
  /// The certified margin of the part r >= part_lo = max(r_lo, next double above
  /// certified_above) (when certified_above < r_hi): a lower bound of -sup (*) over the states
  /// of norm in [part_lo, R] and every gain, i.e. how far the certified part is from a state
  /// with (*) = 0 (the boundary of the claim), in the units of V1'. Unlike
  /// -certified_worst_sup, whose boxes reach below part_lo into the set where (*) is about 0
  /// (so that it is about 0 by construction), it bounds only states of the part's annulus.
  /// Refined in qc::Interval only; the MPFI search (--recheck, which compares verdicts) reports
  /// -certified_worst_sup here.
  double certified_margin_lo = -std::numeric_limits<double>::infinity();
  double witness_sup_lo = 0.0;  ///< lower bound of (*) at the witness
  long boxes = 0;               ///< search boxes evaluated
};

/// The search for gains g (intervals: every gain of a box), annulus radii of interest
/// [r_lo, r_hi] (it stops once the answer for that range is known), R and D.
V1DecreaseThresholds v1_decrease_thresholds(const PositionAxisGainsOf<Interval>& g, double r_lo,
                                            double r_hi, double r_outer, double d_bound,
                                            const V1DecreaseSearch& search = {});

/// Lower and upper bounds [lo, hi] of (*) over a box of states and gains.
struct V1DotSupBounds {
  double lo = 0.0;
  double hi = 0.0;
};

/// Bounds of (*) over a box of a = atan s and x̃2 (and every gain of g), in the form exact in q
/// that the search uses (v1_decrease.cc). Rigorous; tests check it against v1_dot_sup.
V1DotSupBounds v1_dot_sup_bounds(const PositionAxisGainsOf<Interval>& g, const Interval& atan_s,
                                 const Interval& e2, double d_bound);

/// sup_{|d| <= D} V1' of (*) at a point, in double (not rigorous; tests and reports).
double v1_dot_sup(const PositionAxisGains& g, double e1, double e2, double d_bound);

/// sup of (*) over the annulus r <= max(|x̃1|, |x̃2|) <= R in double, exact along each of
/// 65537 lines x̃2 = const in [0, R] (not rigorous: the margin reported for a point).
double v1_dot_sup_on_annulus(const PositionAxisGains& g, double r, double r_outer, double d_bound);

/// The condition (see the file comment) for position axis "x", "y" or "z"; throws
/// InvalidInput for another axis.
std::unique_ptr<Condition> make_v1_decrease_condition(const std::string& axis,
                                                      const V1DecreaseSearch& search = {});

/// The ultimate bound that a certified annulus r <= max(|x̃1|, |x̃2|) <= R gives for the gains
/// of a box (rigorous over the whole gain box; see the file comment).
struct V1UltimateBound {
  double r = 0.0;
  double level_inner = 0.0;     ///< upper bound of c_r = max V1 over the r-square
  double level_outer = 0.0;     ///< lower bound of c_R = min V1 on the R-square's boundary
                                ///< (v1_min_on_square_boundary, within its tolerance)
  bool valid = false;           ///< level_inner < level_outer: the argument applies
  double max_abs_e1_m = 0.0;    ///< |x̃1| < this on {V1 <= c_r} (the position bound) [m]
  double max_abs_e2_m_s = 0.0;  ///< |x̃2| < this on {V1 <= c_r} [m/s]
};

/// min V1 over the boundary of the R-square max(|x̃1|, |x̃2|) = R and every gain of a box,
/// bracketed by a best-first branch and bound over the pieces of the edges x̃1 = R and x̃2 = R
/// (V1 is even, so these two hold the minimum) and the gains, with interval lower bounds of V1
/// on each piece (rigorous) and V1 at the pieces' centres as upper bounds (values of V1 at a
/// boundary point and a gain of the box). It stops when upper - lower <= relative_tolerance ·
/// |upper| (converged) or after max_boxes evaluated boxes; lower is a certified lower bound
/// either way, and when converged it is within relative_tolerance of the minimum.
struct V1BoundaryMinimum {
  double lower = -std::numeric_limits<double>::infinity();  ///< <= min (rigorous)
  double upper = std::numeric_limits<double>::infinity();   ///< >= min (from point values)
  bool converged = false;
  long boxes = 0;  ///< boxes evaluated
};
inline constexpr double kBoundaryRelativeTolerance = 1e-5;
V1BoundaryMinimum v1_min_on_square_boundary(const PositionAxisGainsOf<Interval>& g, double r_outer,
                                            double relative_tolerance = kBoundaryRelativeTolerance,
                                            long max_boxes = 200000);

/// Computes V1UltimateBound for gains (intervals: every gain of the box), r and R.
V1UltimateBound v1_ultimate_bound(const PositionAxisGainsOf<Interval>& g, double r, double r_outer);

}  // namespace qc
