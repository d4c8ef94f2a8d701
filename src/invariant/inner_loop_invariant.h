// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Certified positively invariant sets of the sampled-data inner loop of one attitude axis,
/// the loop as it runs (issue 17): the forward-Euler fal-ESO (16)-(17), the NLSEF (20) on the
/// sampled estimates, the torque held over the sample, b0 possibly different from b, under
/// every disturbance with |f'| = |ω| <= W (and |f| <= D when b ≠ b0) and every rate reference
/// with |v'| <= V'. The map is loops/inner_loop_error_map.h's x[k+1] = F(x[k], p[k]) of the
/// errors x = (ζ, e1, e2); the certificate is about the exact real map (rounding of a double
/// simulation is not part of the loop).
///
/// Method (a box in the eigen-coordinates of the linear part, iterated with interval
/// enclosures of the image; proofs/invariant_sets.md has the long form):
///  1. Linear part: A = ∂F/∂x at x = 0, p = 0 (fal's linear branches), by an interval jet
///     (qc::IntervalJet) through the stepper. H = V^-1 with V the (real Jordan) eigenvectors
///     of mid(A); a set S(R) = {x : |(H·x)_i| <= R_i}.
///  2. Image enclosure: S(R) is cut into cells (a grid in y = H·x); on each cell the mean
///     value form H·F(x̂) + (H·J(X)·H^-1)·(Y - ŷ) with J(X) the interval jet's Jacobian over
///     the cell, plus the inputs: f and Δv as intervals, and (Δf, ΔI) = ∫_0^T (1, T - s)·ω(s) ds
///     by the exact support function of that set, W·∫_0^T |a + b·τ| dτ (convex in (a, b):
///     its maximum over the coefficients' enclosure is at a corner). The result R' bounds
///     |(H·F(x, p))_i| over S(R) and all admissible inputs: F(S(R)) ⊆ S(R').
///     Over a box Θ of gains (certify_inner_loop_invariant(o, box)) the set S(R) is one set
///     for every θ ∈ Θ (the claim is for every gain of the box) and H comes from A at the
///     box's midpoint θ̂. The centre term is a mean-value form in the gains as well (the
///     gains are variables of a second jet, InnerLoopInvariantOptions::gain_mean_value):
///       H·F(x̂, 0, θ) ∈ H·F(x̂, 0, θ̂) + (H·∂F/∂θ(x̂, 0, Θ))·(Θ − θ̂),
///     intersected with the plain enclosure H·F(x̂, 0, Θ) (both contain the set), then the
///     errors' and inputs' part with J over X × P × Θ as above (F(x, p, θ) − F(x̂, 0, θ) by the
///     mean-value theorem at fixed θ). Up to 4 gains are variables: the widest of β1, β2, b0,
///     α1, b and T relative to their midpoints; the others, and δ1, δ2 (fal on jets has no
///     derivative in its breakpoint), stay interval constants. With the gains as interval
///     constants only, the centre's plain enclosure repeats T's width in every term of the
///     map (T multiplies all of them); β1, β2 enter once each and gain nothing.
///  3. Invariance: if R' <= R then S(R') is positively invariant (F(S(R')) ⊆ F(S(R)) ⊆ S(R')).
///     The set is the intersection of that eigen-box with a box in the errors themselves,
///     both iterated (the eigen-box contracts the linear part; the error box keeps ζ from
///     inheriting the eigen-coordinates' cancellations as width).
///  4. Basin: the iteration R_{k+1} = R'(R_k) from the basin box encloses F^k(basin), so the
///     last nested step (at k = basin_samples) certifies S and that the basin is in it from
///     that sample on. It stops when no radius shrinks by more than stop_relative.
///  5. Ultimate bound: on S(R*) write F(x, p) = A_c·x + G_c·p + φ(x, p) with A_c, G_c the
///     midpoints and φ enclosed over S(R*) by the same cells (φ = 0 where fal is linear, up to
///     rounding). Every trajectory in S(R*) then has, after N samples,
///     |x_i| <= Σ_{j<N} h_{G_c P ⊕ Φ}(A_c^jᵀ e_i) + h_{S(R*)}(A_c^Nᵀ e_i): in the linear
///     case this is the minimal robust invariant set's support (the series Σ A^k W) up to
///     the tail, which is the test that can fail (tests/invariant).
///  6. Refutation: if A is not Schur stable (an eigenvalue of modulus > 1, shown by the sign of
///     the characteristic polynomial at ±1 or by the enclosure of the real pair), a trajectory
///     from a small error with p = 0 is followed until it leaves the given bound; it is then
///     re-run in interval arithmetic, and the verdict is `falsified` only if the enclosure at
///     that sample (or at one of up to 20 samples after it) lies wholly outside the bound.
///     Over a box of gains two enclosures are tried, either of which proves it: the gains as
///     interval constants, and a mean-value form in the gains:
///     x_k(θ) ∈ x_k(θ̂) + H^-1·D_k·(Θ − θ̂), with y_k(θ̂) = H x_k(θ̂) propagated at the point
///     θ̂ and D_k ⊇ H·∂x_k/∂θ over Θ by D_{k+1} = (H J_x H^-1) D_k + H J_θ (J over the
///     enclosure of x_k(Θ) and Θ, D_0 = 0). The inputs are functions of T (ω = W held:
///     Δf = W·T, ΔI = W·T²/2, f[k] = k·W·T, cut off at the box's largest T), so the same
///     admissible disturbance drives every θ of the box.

#include <array>
#include <string>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/verdict.h"

namespace qc {

/// What the certifier assumes and how hard it works.
struct InnerLoopInvariantOptions {
  AdrcAxisParams params{};        ///< ESO and NLSEF gains (default: Table 2 roll)
  double b_true = 500.0;          ///< the plant's 1/I [1/(kg·m²)] (params.eso.b0 is the ESO's)
  double sample_period_s = 1e-3;  ///< T [s]
  double omega_bound = 300.0;     ///< W: |ω| = |f'| <= W [rad/s³]
  double v_dot_bound = 0.0;       ///< V': |v'| <= V' [rad/s²] (0: v constant)
  /// D: |f| <= D [rad/s²]. With b = b0 F does not depend on f and D is not used; with b ≠ b0
  /// it must be > 0 (the certificate then holds only while |f| <= D).
  double f_bound = 0.0;
  /// Half-widths of the basin box around 0 in (ζ [rad/s], e1 [rad/s], e2 [rad/s²]); also the
  /// start of the invariant-set iteration.
  std::array<double, 3> basin_half_widths{1.0, 0.01, 10.0};
  /// Bound of the refutation: a trajectory whose error leaves this box is reported
  /// (ζ, e1, e2, same units).
  std::array<double, 3> divergence_bound{1e6, 1e6, 1e9};
  int cells_per_axis = 4;             ///< grid of one image enclosure, per eigen-coordinate
  int remainder_cells_per_axis = 16;  ///< grid of the remainder's enclosure, per error
  int max_iterations = 3000;          ///< of the invariant-set and the basin iterations each
  double stop_relative = 1e-3;        ///< stop when no radius shrinks by more than this share
  /// A radius whose image is larger is set to its image times (1 + inflation), so that an
  /// iteration that starts inside the invariant set overshoots it and can then nest.
  double inflation = 0.05;
  /// Every recorded radius of the iteration is its image's times (1 + this) (capped so that a
  /// nested step stays nested): an enclosure with room for the rounding of another interval
  /// arithmetic, so that the MPFI recheck (recheck_inner_loop_invariant) can confirm it.
  double certificate_slack = 1e-9;
  int basin_retries = 3;             ///< retries from a smaller basin when the iteration fails
  double basin_retry_factor = 0.1;   ///< the basin's shrink factor per retry
  int max_ultimate_samples = 20000;  ///< most terms N of one ultimate-bound series
  int max_ultimate_rounds = 30;      ///< most rounds of the ultimate bound (step 5)
  /// Step 5 is computed; false skips it (ultimate_bounds = invariant_bounds, rounds 0).
  bool ultimate_bound = true;
  /// Stop the invariant-set iteration at its first nested step instead of refining S further
  /// (stop_relative). The reach bound is final there: later steps shrink S, not the transient.
  bool stop_at_first_invariant = false;
  /// Most samples a refutation trajectory is followed (step 6).
  long max_refutation_samples = 200000;
  /// The mean-value form in the gains (step 2 and 6 of the file comment): a box's widest gains
  /// are variables of the jets. false: every gain is an interval constant (the form before it,
  /// kept for comparison; both are sound).
  bool gain_mean_value = true;
  /// Throws InvalidInput naming the key and the allowed range.
  void validate() const;
};

/// The certified set and what it implies.
struct InnerLoopInvariantResult {
  Verdict verdict = Verdict::kUndecided;  ///< certified, falsified (diverges) or undecided
  std::string reason;                     ///< why (always set)
  // The linear part at the origin.
  std::array<std::array<double, 3>, 3> linear_map{};  ///< mid(A)
  std::vector<double> eigenvalues_re, eigenvalues_im;
  double spectral_radius = 0.0;  ///< of mid(A)
  // The invariant set S = {x : |(H x)_i| <= radii_i, |x_i| <= half_widths_i}.
  std::array<std::array<double, 3>, 3> coordinates{};  ///< H (rows)
  std::array<double, 3> radii{};                       ///< R (eigen-coordinates)
  std::array<double, 3> half_widths{};                 ///< B (ζ, e1, e2)
  /// sup |ζ|, |e1|, |e2| over S (certified).
  std::array<double, 3> invariant_bounds{};
  /// Certified bounds of |ζ|, |e1|, |e2| from `ultimate_samples` samples on, for every
  /// trajectory in S (step 5 of the file comment); never above invariant_bounds.
  std::array<double, 3> ultimate_bounds{};
  long ultimate_samples = 0;
  int ultimate_rounds = 0;
  /// Enclosure of the nonlinear remainder φ over S (0 where fal is linear).
  std::array<double, 3> remainder_bounds{};
  /// sup over every sample k >= 0 of |ζ|, |e1|, |e2| over every trajectory from the basin box
  /// under every admissible input (certified): the hull of the basin box, of the enclosures
  /// S(Q_k) of F^k(basin) up to the nested step, and of S. The set ∪_k F^k(basin) is then a
  /// positively invariant set that contains the basin and lies inside this box.
  std::array<double, 3> reach_bounds{};
  /// The radii Q_0, ..., Q_n of the iteration that certified S, in the order computed
  /// (6 each: the eigen-coordinates' R, then the errors' B): F(S(Q_k)) ⊆ S(Q_{k+1}) for
  /// k < n and Q_n the certified set's (with nesting steps, Q_{k+1} <= Q_k, in between). A
  /// recheck re-verifies these inclusions (recheck_inner_loop_invariant).
  std::vector<std::array<double, 6>> iterates;
  /// Every state of the basin box |x_i| <= basin_half_widths_i is in S from this sample on
  /// (the index of the iteration that certified S). The box is the options' one, or smaller
  /// after retries (InnerLoopInvariantOptions::basin_retries).
  long basin_samples = -1;
  std::array<double, 3> basin_half_widths{};
  int iterations = 0;  ///< image enclosures computed (both iterations)
  long cells = 0;      ///< cells evaluated
  // Refutation (verdict falsified): the diverging trajectory.
  std::array<double, 3> divergence_start{};  ///< x[0]
  /// The trajectory is refute_inner_loop_bound's (b), driven by ω = +W, v' = +V' (else (a)).
  bool divergence_driven = false;
  long divergence_samples = 0;                    ///< the sample where it leaves the bound
  std::array<double, 3> divergence_reached_lo{};  ///< lower bounds of |x_i| there (interval)
  double wall_time_s = 0.0;
};

/// A box of the loop's gains, plant gain and period (gain-region's boxes). The exponents α, σ1
/// must be fixed values; with b and b0 not one fixed value the loop depends on f, and
/// InnerLoopInvariantOptions::f_bound must be > 0.
struct InnerLoopGainBox {
  AdrcAxisParamsOf<Interval> params{};
  Interval b_true{500.0};
  Interval sample_period_s{1e-3};
};

/// Certifies an invariant set valid for every point of `box` (o.params, o.b_true and
/// o.sample_period_s are not used; the verdict falsified needs the divergence enclosure over
/// the whole box to leave the bound).
InnerLoopInvariantResult certify_inner_loop_invariant(const InnerLoopInvariantOptions& o,
                                                      const InnerLoopGainBox& box);

/// Certifies (or refutes) an invariant set of the loop of `o`. Throws InvalidInput for bad
/// options; stops at the next iteration on an interrupt (qc::interrupt_requested) with
/// verdict undecided and reason "interrupted".
InnerLoopInvariantResult certify_inner_loop_invariant(const InnerLoopInvariantOptions& o);

/// Step 6 alone, for a bound: validated trajectories from the basin box under admissible
/// inputs, each followed for at most o.max_refutation_samples samples until it leaves
/// o.divergence_bound:
///  (a) from e1 = 1e-2·basin e1 with no disturbance (p = 0);
///  (b) from 0 with ω = +W and v' = +V' held (and, with b ≠ b0, ω = 0 once one more sample
///      would take |f| past D, so |f| <= D throughout).
/// Each is found in double at the centre of the box and re-run in interval arithmetic over the
/// whole box; the verdict is falsified when the enclosure at some sample lies wholly outside
/// the bound in some error (then no invariant set containing the basin lies inside it, for
/// any gain of the box), else undecided. divergence_* report the trajectory.
InnerLoopInvariantResult refute_inner_loop_bound(const InnerLoopInvariantOptions& o,
                                                 const InnerLoopGainBox& box);

/// Re-verifies in MPFI at `precision_bits` the certificate `r` that
/// certify_inner_loop_invariant(o, box) gave (verdict certified): every recorded inclusion
/// F(S(Q_k)) ⊆ S(Q_{k+1}) (r.iterates), the nesting of the last, and r.reach_bounds and
/// r.invariant_bounds as bounds of the sets, with the same templated map, the interval jet
/// and the coordinates' inverse enclosed in MPFI. True when every one holds. Throws
/// std::invalid_argument when r is not certified.
bool recheck_inner_loop_invariant(const InnerLoopInvariantOptions& o, const InnerLoopGainBox& box,
                                  const InnerLoopInvariantResult& r, long precision_bits = 113);

/// ∫_0^T |a + b·τ| dτ as an enclosure (upper bound .hi()) for point a, b [same unit as a·T].
/// The support function of {∫_0^T (1, T - s)·ω(s) ds : |ω| <= 1} in direction (a, b).
double abs_linear_integral_upper(double a, double b, double T);

}  // namespace qc
