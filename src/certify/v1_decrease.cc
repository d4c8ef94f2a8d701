// SPDX-License-Identifier: MIT
#include "quadcert/certify/v1_decrease.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <type_traits>
#include <vector>

#include "quadcert/certify/condition_inputs.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/mpfi_interval.h"
#include "quadcert/loops/position_lyapunov.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Lines x̃2 = ξ in [0, R] of the double (reporting-only) evaluation of the margin.
constexpr int kDoubleGridLines = 65536;
/// Pieces of the 1-D searches of v1_ultimate_bound (lower bounds of V1 along a line) and the
/// largest number of halvings of one piece there.
constexpr int kLinePieces = 256;
constexpr int kLineMaxDepth = 24;
/// Bisection steps for the largest |x̃1|, |x̃2| on the sublevel set (relative 2^-24 of the bracket).
constexpr int kExtentBisections = 24;

/// An interval scalar [lo, hi] (doubles) of the kind of `like`, at its precision.
Interval make_like(const Interval&, double lo, double hi) { return Interval(lo, hi); }
MpfiInterval make_like(const MpfiInterval& like, double lo, double hi) {
  return MpfiInterval(lo, hi, like.precision());
}

/// The terms of the search that depend on the gains and D only, fixed once per search.
template <class I>
struct SearchGains {
  PositionAxisGainsOf<I> g;
  std::array<I, 2> sd;  ///< σ·D for σ = +1, -1 (exact)
  SearchGains(const PositionAxisGainsOf<I>& gains, const I& d_bound)
      : g(gains), sd{d_bound, -d_bound} {}
};

/// Bounds of (*) over a box that are exact in q = m·a + n·atan w (a = atan s). V1' under
/// d = σ·D (σ = ±1) is the one form position_v1_dot_disturbed_given_q
/// (loops/position_lyapunov.h), l·(-q² + σ·D·q) + (σ·D·k·x̃2 - k·n·|x̃2|·|atan w|), and (*) is
/// the larger of the two. Over a box, q ranges over an interval Q and the q term is concave
/// with its vertex at σ·D/2: its largest value over Q is at the vertex clipped to Q and its
/// smallest at an end of Q, so it is evaluated there on point intervals of q, and the state
/// term (the rest of the box, as intervals) is added once per σ. This is much tighter than
/// the plain interval form of (*), which maximises -l·q² and l·|q|·D at different q.
/// Returns {lower, upper}.
template <class I>
std::pair<double, double> q_exact_bounds(const SearchGains<I>& sg, const I& e2, const I& atan_s,
                                         const I& atan_w) {
  const auto& g = sg.g;
  const I q = position_law_q_given_atans(g, atan_s, atan_w);
  const auto parabola_at = [&](double at, const I& d) {
    return position_v1_dot_q_parabola(make_like(q, at, at), d);
  };
  // The state term of the one form, d·k·x̃2 - k·n·|x̃2|·|atan w|, from its two pieces, each
  // evaluated once: the push is odd in d (σ = -1 negates it exactly).
  const I damping = position_v1_damping_term(g, e2, atan_w);
  const I push = position_v1_disturbance_push(g, e2, sg.sd[0]);
  double lower = -kInf, upper = -kInf;
  for (std::size_t i = 0; i < 2; ++i) {
    const I& d = sg.sd[i];
    const double vertex = std::clamp(d.lo() / 2.0, q.lo(), q.hi());
    const I rest = (i == 0 ? push : -push) - damping;
    // The smallest parabola value is at an end of Q; l > 0, so the smallest q term is l times
    // the smaller of the two (one product by l and one addition of `rest`, as in the one form).
    const double h_min = std::min(parabola_at(q.lo(), d).lo(), parabola_at(q.hi(), d).lo());
    upper = std::max(upper, I(g.l * parabola_at(vertex, d) + rest).hi());
    lower = std::max(lower, I(g.l * make_like(q, h_min, h_min) + rest).lo());
  }
  return {lower, upper};
}

/// tan over an interval inside (-π/2, π/2): tan is increasing there, so its range is the hull
/// of its values at the ends, each sin/cos on a point interval (rigorous, no dependency loss).
template <class I>
I tan_increasing(const I& a) {
  using std::cos;
  using std::sin;
  const I lo = lower_point(a), hi = upper_point(a);
  return hull(sin(lo) / cos(lo), sin(hi) / cos(hi));
}

/// A box of the search coordinates: a = atan s in [a_lo, a_hi], ξ = x̃2 in [xi_lo, xi_hi].
struct SearchBox {
  double a_lo, a_hi, xi_lo, xi_hi;
};

/// Bounds over a search box and the whole gain box: of (*) and of the state's max-norm
/// N = max(|x̃1|, |x̃2|) with x̃1 = (tan a - l·ξ)/k.
struct SearchBounds {
  double sup_lo = 0.0, sup_hi = 0.0;  ///< (*)
  double norm_lo = 0.0, norm_hi = 0.0;
};

template <class I>
SearchBounds bound_box(const SearchGains<I>& sg, const SearchBox& b) {
  using std::abs;
  using std::atan;
  const auto& g = sg.g;
  const I a = make_like(g.k, b.a_lo, b.a_hi);
  const I xi = make_like(g.k, b.xi_lo, b.xi_hi);
  const I w = velocity_argument(g, xi);
  const I atan_w = atan(w);
  const auto [sup_lo, sup_hi] = q_exact_bounds(sg, xi, a, atan_w);
  const I e1 = (tan_increasing(a) - w) / g.k;  // s = tan a = k·x̃1 + l·x̃2
  const I abs_e1 = abs(e1);
  SearchBounds out;
  out.sup_lo = sup_lo;
  out.sup_hi = sup_hi;
  out.norm_lo = std::max(abs_e1.lo(), b.xi_lo);
  out.norm_hi = std::max(abs_e1.hi(), b.xi_hi);
  return out;
}

/// A search box waiting in the queue with its bounds; the queue pops the largest norm_hi first.
struct Queued {
  SearchBox box;
  SearchBounds bounds;
};
struct ByNormHi {
  bool operator()(const Queued& x, const Queued& y) const {
    return x.bounds.norm_hi < y.bounds.norm_hi;
  }
};

/// An upper bound of sup (*) over the states of norm N in [part_lo, R] and every gain, for a
/// certified part whose r starts at part_lo (> certified_above): every such state lies in one
/// of the boxes `good` shown good with norm_hi >= part_lo (the search popped every box of
/// larger norm_hi, best-first, before it stopped). Starts from the largest upper bound of (*)
/// among those and splits the box holding it (largest sup_hi first, by the search's rule, no
/// smaller than its smallest widths), dropping the parts whose norm lies below part_lo or above
/// R, until the upper bound is within search.margin_relative_tolerance of a value of (*) at a
/// box centre of that norm range, or after search.margin_refine_boxes boxes. The certified
/// margin is minus this bound: a lower bound of -sup (*) over the part's annulus (for its
/// smallest r, so for every r of the part), the distance of the certificate from (*) = 0.
template <class I>
double refine_certified_sup(const SearchGains<I>& sg, std::vector<Queued> good, double part_lo,
                            double r_outer, double min_a, double min_xi,
                            const V1DecreaseSearch& search) {
  struct BySupHi {
    bool operator()(const Queued& x, const Queued& y) const {
      return x.bounds.sup_hi < y.bounds.sup_hi;
    }
  };
  std::priority_queue<Queued, std::vector<Queued>, BySupHi> queue;
  for (auto& q : good) {
    if (q.bounds.norm_hi >= part_lo) queue.push(std::move(q));
  }
  if (queue.empty()) return kInf;  // nothing to refine: the caller keeps the search's bound
  double lower = -kInf;            // a value of (*) in the part's annulus (lower bound)
  long boxes = 0;
  while (boxes < search.margin_refine_boxes) {
    const Queued top = queue.top();
    if (top.bounds.sup_hi - lower <= search.margin_relative_tolerance * -top.bounds.sup_hi) break;
    const SearchBox& b = top.box;
    const double wa = b.a_hi - b.a_lo, wx = b.xi_hi - b.xi_lo;
    if (wa <= min_a && wx <= min_xi) break;  // the smallest boxes: the bound stays
    queue.pop();
    SearchBox lo = b, hi = b;
    if (wa / min_a >= wx / min_xi) {
      lo.a_hi = hi.a_lo = 0.5 * (b.a_lo + b.a_hi);
    } else {
      lo.xi_hi = hi.xi_lo = 0.5 * (b.xi_lo + b.xi_hi);
    }
    for (const SearchBox& c : {lo, hi}) {
      ++boxes;
      const SearchBounds sb = bound_box(sg, c);
      if (sb.norm_lo > r_outer || sb.norm_hi < part_lo) continue;  // not in the part's annulus
      const double ac = 0.5 * (c.a_lo + c.a_hi), xc = 0.5 * (c.xi_lo + c.xi_hi);
      const SearchBounds pb = bound_box(sg, {ac, ac, xc, xc});
      if (pb.norm_lo >= part_lo && pb.norm_hi <= r_outer) lower = std::max(lower, pb.sup_lo);
      queue.push({c, sb});
    }
    if (queue.empty()) return kInf;
  }
  return queue.top().bounds.sup_hi;
}

template <class I>
V1DecreaseThresholds search_thresholds(const PositionAxisGainsOf<I>& g, double r_lo, double r_hi,
                                       double r_outer, const I& d_bound,
                                       const V1DecreaseSearch& search) {
  // Every state of the annulus with x̃2 >= 0 (the other half is its mirror image: (*) is even)
  // has |s| <= (k + l)·R, so a = atan s lies in [-A, A] with A below π/2.
  // Everything that shapes the search tree (the root box, the smallest boxes) is computed in
  // double-based intervals from the bounds of the gains alone, so that the MPFI re-check
  // (--recheck) of a certified part builds the same tree as the search that certified it.
  const Interval k(g.k.lo(), g.k.hi()), l(g.l.lo(), g.l.hi());
  const double a_max = atan((k + l) * r_outer).hi();
  if (!(cos(Interval(a_max)).lo() > 0.0)) {
    throw InvalidInput("v1-decrease: " + std::string(kV1DecreaseOuterRadiusKey) + " = " +
                       format_number(r_outer) +
                       " is too large for the search (atan s reaches π/2)");
  }
  // Smallest search boxes: the configured fractions, or coarser where the gain box itself
  // spreads the norm more. At a state of norm N the gains move N by about N·(Δk/k + Δl/l),
  // while a search box moves it by (l/k)·Δξ and Δa/k; refining a search box below a fraction
  // of the gains' spread cannot tighten the thresholds.
  const double spread = search.spread_reference_norm_m * (k.width() / k.lo() + l.width() / l.lo()) *
                        search.gain_spread_fraction;
  const double min_a = std::max(2.0 * a_max * search.min_atan_width_fraction, k.lo() * spread);
  const double min_xi =
      std::max(r_outer * search.min_state_width_fraction, k.lo() / l.hi() * spread);
  const SearchGains<I> sg(g, d_bound);
  V1DecreaseThresholds t;
  std::priority_queue<Queued, std::vector<Queued>, ByNormHi> queue;
  const auto push = [&](const SearchBox& b) {
    ++t.boxes;
    const SearchBounds sb = bound_box(sg, b);
    if (sb.norm_lo > r_outer) return;  // outside the annulus for every gain of the box
    queue.push({b, sb});
  };
  const auto witness = [&](double norm_lo, double norm_hi, double sup_lo) {
    // Every state of the box is bad for every gain (sup_lo >= 0) and lies in the annulus of
    // every r <= norm_lo (norm_hi <= R).
    if (sup_lo >= 0.0 && norm_hi <= r_outer && norm_lo > t.falsified_to) {
      t.falsified_to = norm_lo;
      t.witness_sup_lo = sup_lo;
    }
  };
  push({-a_max, a_max, 0.0, r_outer});
  bool certify_done = false;
  std::vector<Queued> good;  // boxes shown good before the certification ended
  while (!queue.empty()) {
    const Queued top = queue.top();
    if (!certify_done && (t.boxes >= search.max_state_boxes || top.bounds.norm_hi < r_lo)) {
      // Every box not yet shown good is in the queue, with norm_hi <= top's.
      t.certified_above = top.bounds.norm_hi;
      certify_done = true;
    }
    if (certify_done &&
        (t.boxes >= search.max_state_boxes ||
         top.bounds.norm_hi <= std::max(t.falsified_to, r_lo) || t.certified_above < r_lo)) {
      break;  // no witness that matters is left to find
    }
    if (t.falsified_to >= r_hi) break;  // the whole r range is falsified
    queue.pop();
    const SearchBounds& sb = top.bounds;
    if (sb.sup_hi < 0.0) {  // (*) < 0 on the box for every gain
      if (!certify_done) {
        t.certified_worst_sup = std::max(t.certified_worst_sup, sb.sup_hi);
        good.push_back(top);
      }
      continue;
    }
    witness(sb.norm_lo, sb.norm_hi, sb.sup_lo);
    const SearchBox& b = top.box;
    const double wa = b.a_hi - b.a_lo, wx = b.xi_hi - b.xi_lo;
    if (wa <= min_a && wx <= min_xi) {
      if (!certify_done) {
        // The largest norm a state not shown good can have: the certificate starts above it.
        t.certified_above = sb.norm_hi;
        certify_done = true;
      }
      // A witness at the box's centre (a point of the search coordinates).
      const double ac = 0.5 * (b.a_lo + b.a_hi), xc = 0.5 * (b.xi_lo + b.xi_hi);
      const SearchBounds pb = bound_box(sg, {ac, ac, xc, xc});
      witness(pb.norm_lo, pb.norm_hi, pb.sup_lo);
      continue;
    }
    SearchBox lo = b, hi = b;
    if (wa / min_a >= wx / min_xi) {
      const double c = 0.5 * (b.a_lo + b.a_hi);
      lo.a_hi = c;
      hi.a_lo = c;
    } else {
      const double c = 0.5 * (b.xi_lo + b.xi_hi);
      lo.xi_hi = c;
      hi.xi_lo = c;
    }
    push(lo);
    push(hi);
  }
  if (!certify_done) {
    // Stopped by a witness for the whole r range, or every state of the annulus shown good.
    t.certified_above = queue.empty() ? -kInf : queue.top().bounds.norm_hi;
  }
  t.certified_margin_lo = -t.certified_worst_sup;
  // The margin is refined in Interval only: the MPFI re-check (--recheck) compares verdicts,
  // which the refinement never changes, and would take several times longer with it.
  if (std::is_same_v<I, Interval> && t.certified_above < r_hi) {
    const double part_lo = std::max(r_lo, std::nextafter(t.certified_above, kInf));
    t.certified_margin_lo = -refine_certified_sup(sg, std::move(good), part_lo, r_outer,
                                                  min_a / search.margin_width_divisor,
                                                  min_xi / search.margin_width_divisor, search);
    if (!(t.certified_margin_lo > -t.certified_worst_sup)) {
      t.certified_margin_lo = -t.certified_worst_sup;
    }
  }
  return t;
}

class V1DecreaseCondition : public Condition {
 public:
  V1DecreaseCondition(std::string axis, V1DecreaseSearch search)
      : axis_(std::move(axis)),
        search_(search),
        gains_(PositionAxisSlots::declare(in_, axis_, PositionGainInputs::kAll)),
        radius_(in_.condition_key(kV1DecreaseInnerRadiusKey, "max(m, m/s)")),
        outer_radius_(in_.condition_key(kV1DecreaseOuterRadiusKey, "max(m, m/s)")),
        disturbance_(in_.condition_key(kV1DecreaseDisturbanceKey, "m/s^2")) {}
  std::string name() const override { return "v1-decrease"; }
  std::string claim() const override {
    return "Theorem 1 under a bounded disturbance: V1' < 0 along the position error system "
           "(7)-(9) of axis " +
           axis_ +
           " with x~2' = tau - xdd^d + d, for every |d| <= v1_decrease.d_bound_m_s2 and every "
           "state with v1_decrease.r <= max(|x~1|, |x~2|) <= v1_decrease.r_outer. A "
           "certificate gives ultimate boundedness in the smallest sublevel set of V1 holding "
           "the r-square (summary: its |x~1| extent), not |x~1| <= r";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"minus_sup_v1dot", "-sup over the annulus and |d| <= D of V1'", true}};
  }
  void check_values(const std::vector<Interval>& v) const override {
    const InputValues<Interval> in(v);
    for (const InputSlot gain : gains_.all()) {
      if (!(in[gain].lo() > 0.0)) {
        throw InvalidInput("v1-decrease: " + key(gain) + " = " + range_text(in[gain]) +
                           ": must be > 0 (Theorem 1's hypothesis)");
      }
    }
    const Interval& d = in[disturbance_];
    if (!d.degenerate()) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseDisturbanceKey + " = " +
                         range_text(d) + ": must be a fixed value, not a range");
    }
    if (!(d.lo() >= 0.0)) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseDisturbanceKey + " = " +
                         format_number(d.lo()) + ": must be >= 0 (the bound D on |d|)");
    }
    const Interval& ro = in[outer_radius_];
    if (!ro.degenerate()) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseOuterRadiusKey + " = " +
                         range_text(ro) + ": must be a fixed value, not a range");
    }
    if (!(ro.lo() > 0.0)) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseOuterRadiusKey + " = " +
                         format_number(ro.lo()) + ": must be > 0");
    }
    const Interval& r = in[radius_];
    if (!(r.lo() >= 0.0 && r.hi() < ro.lo())) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseInnerRadiusKey + " = " +
                         range_text(r) + ": must lie in [0, " + kV1DecreaseOuterRadiusKey +
                         ") = [0, " + format_number(ro.lo()) + ")");
    }
  }
  std::vector<double> evaluate(const std::vector<double>& v) const override {
    // An estimate of the margin (reports only, never used to decide): -sup of (*) over the
    // annulus, exact along each line x̃2 = ξ of a grid (v1_dot_sup_on_annulus).
    const InputValues<double> in(v);
    return {
        -v1_dot_sup_on_annulus(gains_.read(in), in[radius_], in[outer_radius_], in[disturbance_])};
  }
  std::vector<Interval> evaluate(const std::vector<Interval>& v) const override {
    return decide(v).margins;
  }
  std::vector<MpfiInterval> evaluate(const std::vector<MpfiInterval>& v) const override {
    const Interval m = decide(v).margins[0];
    const long prec = v[0].precision();
    return {MpfiInterval(m.lo(), m.hi(), prec)};
  }
  BoxDecision decide(const std::vector<Interval>& v) const override { return decide_impl(v); }
  BoxDecision decide(const std::vector<MpfiInterval>& v) const override { return decide_impl(v); }

  std::map<std::string, double> summarize(const std::vector<std::vector<Interval>>& values,
                                          const std::vector<Verdict>& verdicts,
                                          const std::vector<bool>& touches) const override {
    (void)touches;
    std::map<std::string, double> out;
    std::size_t best = values.size();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (verdicts[i] != Verdict::kCertified) continue;
      if (best == values.size() || values[i][radius_.index].lo() < values[best][radius_.index].lo())
        best = i;
    }
    if (best == values.size()) return out;
    const InputValues<Interval> b(values[best]);
    const PositionAxisGainsOf<Interval> g = gains_.read(b);
    const V1UltimateBound u = v1_ultimate_bound(g, b[radius_].lo(), b[outer_radius_].lo());
    out["smallest_certified_r"] = u.r;
    out["smallest_certified_r_at_k_lo"] = g.k.lo();
    out["smallest_certified_r_at_k_hi"] = g.k.hi();
    out["smallest_certified_r_at_l_lo"] = g.l.lo();
    out["smallest_certified_r_at_l_hi"] = g.l.hi();
    out["v1_level_inner_square"] = u.level_inner;
    out["v1_level_outer_square_boundary"] = u.level_outer;
    out["ultimate_bound_applies"] = u.valid ? 1.0 : 0.0;
    if (u.valid) {
      out["ultimate_bound_abs_e1_m"] = u.max_abs_e1_m;
      out["ultimate_bound_abs_e2_m_s"] = u.max_abs_e2_m_s;
    }
    return out;
  }

 private:
  static std::string range_text(const Interval& x) {
    return x.degenerate() ? format_number(x.lo())
                          : "[" + format_number(x.lo()) + ", " + format_number(x.hi()) + "]";
  }
  const std::string& key(InputSlot slot) const { return in_.inputs()[slot.index].key; }
  /// The search for the values v (inputs() order) after checking them.
  template <IntervalScalar I>
  V1DecreaseThresholds thresholds(const std::vector<I>& v) const {
    const InputValues<I> in(v);
    const PositionAxisGainsOf<I> g = gains_.read(in);
    const I& r = in[radius_];
    const double r_outer = fixed_input_value(in[outer_radius_], name(), kV1DecreaseOuterRadiusKey);
    fixed_input_value(in[disturbance_], name(), kV1DecreaseDisturbanceKey);
    if (!(r.lo() >= 0.0 && r.hi() < r_outer) ||
        !(g.m.lo() > 0.0 && g.n.lo() > 0.0 && g.k.lo() > 0.0 && g.l.lo() > 0.0)) {
      throw InvalidInput("v1-decrease: need 0 <= r < r_outer and gains > 0 on every box");
    }
    return search_thresholds(g, r.lo(), r.hi(), r_outer, in[disturbance_], search_);
  }
  static BoxDecision certified_decision(const V1DecreaseThresholds& t) {
    // -sup (*) over the certified part's annulus lies in [certified_margin_lo, ...]; its
    // upper end is not tracked.
    BoxDecision d;
    d.verdict = Verdict::kCertified;
    d.margins = {Interval(t.certified_margin_lo, kInf)};
    d.worst_margin_lo = d.margins[0].lo();
    return d;
  }
  static BoxDecision falsified_decision(const V1DecreaseThresholds& t) {
    BoxDecision d;
    d.verdict = Verdict::kFalsified;
    d.margins = {Interval(-kInf, -t.witness_sup_lo)};
    d.worst_margin_lo = -kInf;
    return d;
  }
  static BoxDecision undecided_decision() {
    BoxDecision d;
    d.margins = {Interval(-kInf, kInf)};
    d.worst_margin_lo = -kInf;
    return d;
  }
  template <IntervalScalar I>
  BoxDecision decide_impl(const std::vector<I>& v) const {
    const V1DecreaseThresholds t = thresholds(v);
    const I& r = v[radius_.index];
    if (t.certified_above < r.lo()) return certified_decision(t);
    if (t.falsified_to >= r.hi()) {
      if constexpr (std::is_same_v<I, Interval>) {
        // The branch and bound checks a falsified box's midpoint (region.h): keep a box
        // falsified only if its midpoint is falsified by this same search, so the two agree.
        const bool is_point =
            std::all_of(v.begin(), v.end(), [](const I& x) { return x.degenerate(); });
        if (!is_point && decide_impl(midpoint_values(v)).verdict != Verdict::kFalsified) {
          return undecided_decision();
        }
      }
      return falsified_decision(t);
    }
    return undecided_decision();
  }
  static std::vector<Interval> midpoint_values(const std::vector<Interval>& v) {
    std::vector<Interval> mid;
    for (const auto& x : v) mid.emplace_back(x.mid());
    return mid;
  }

 public:
  std::optional<std::size_t> monotone_input() const override { return radius_.index; }
  MonotoneDecision decide_monotone(const std::vector<Interval>& v) const override {
    const V1DecreaseThresholds t = thresholds(v);
    MonotoneDecision md;
    const double r_lo = v[radius_.index].lo(), r_hi = v[radius_.index].hi();
    if (t.certified_above < r_hi) {
      // (*) < 0 at every norm > certified_above: certified from the next double up.
      md.certified_from = std::max(r_lo, std::nextafter(t.certified_above, kInf));
      if (t.certified_above < r_lo) md.certified_from = r_lo;
      md.certified = certified_decision(t);
    }
    if (t.falsified_to >= r_lo) {
      const double to = std::min(t.falsified_to, r_hi);
      // The falsified part's midpoint must be falsified by the same search (region.h checks
      // it); the point's own search finds its own witness, so check it here.
      std::vector<Interval> mid = midpoint_values(v);
      mid[radius_.index] = Interval(Interval(r_lo, to).mid());
      if (decide_impl(mid).verdict == Verdict::kFalsified) {
        md.falsified_to = to;
        md.falsified = falsified_decision(t);
      }
    }
    return md;
  }

 private:
  std::string axis_;
  V1DecreaseSearch search_;
  InputList in_;
  PositionAxisSlots gains_;  ///< m, n, k, l of the axis
  InputSlot radius_;         ///< r: the annulus' inner radius (the monotone input)
  InputSlot outer_radius_;   ///< R
  InputSlot disturbance_;    ///< D
};

/// Lower bound of V1 over the segment {(e1, e2) : e1 in [a1, b1], e2 in [a2, b2]} (one of the
/// two is a point), by bisection into kLinePieces pieces refined while a piece's lower bound
/// is below `target`: returns true when every piece's lower bound is > target.
bool v1_above_on_segment(const PositionAxisGainsOf<Interval>& g, Interval e1, Interval e2,
                         double target) {
  struct Piece {
    Interval e1, e2;
    int depth;
  };
  const bool along_e1 = e1.width() > 0.0;
  std::vector<Piece> stack;
  const Interval& span = along_e1 ? e1 : e2;
  for (int i = 0; i < kLinePieces; ++i) {
    const double lo = span.lo() + span.width() * i / kLinePieces;
    const double hi =
        i + 1 == kLinePieces ? span.hi() : span.lo() + span.width() * (i + 1) / kLinePieces;
    const Interval piece(std::min(lo, hi), std::max(lo, hi));
    stack.push_back({along_e1 ? piece : e1, along_e1 ? e2 : piece, 0});
  }
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    if (position_v1(g, p.e1, p.e2).lo() > target) continue;
    if (p.depth >= kLineMaxDepth) return false;
    const auto [a, b] = bisect(along_e1 ? p.e1 : p.e2);
    stack.push_back({along_e1 ? a : p.e1, along_e1 ? p.e2 : a, p.depth + 1});
    stack.push_back({along_e1 ? b : p.e1, along_e1 ? p.e2 : b, p.depth + 1});
  }
  return true;
}

/// One box of the branch and bound of v1_min_on_square_boundary: a piece of an edge and a box
/// of gains, with the interval lower bound of V1 over both.
struct EdgeNode {
  Interval e1, e2;
  PositionAxisGainsOf<Interval> g;
  double lo = 0.0;
};
struct ByLoAscending {
  bool operator()(const EdgeNode& x, const EdgeNode& y) const { return x.lo > y.lo; }
};

/// The piece of a box of gains (m, n, k, l in that order).
Interval& gain_at(PositionAxisGainsOf<Interval>& g, int i) {
  return i == 0 ? g.m : i == 1 ? g.n : i == 2 ? g.k : g.l;
}

}  // namespace

V1BoundaryMinimum v1_min_on_square_boundary(const PositionAxisGainsOf<Interval>& g, double r_outer,
                                            double relative_tolerance, long max_boxes) {
  // V1 is even, so the edges x̃1 = R and x̃2 = R (each over [-R, R]) hold the minimum over the
  // whole boundary. Best-first on the lower bound: the popped box's lower bound is below every
  // other box's, hence a lower bound of the minimum; V1 at the centre of a box (point state,
  // point gains) is a value of V1 on the boundary at a gain of the box, hence an upper bound.
  std::priority_queue<EdgeNode, std::vector<EdgeNode>, ByLoAscending> queue;
  V1BoundaryMinimum out;
  const auto centre_value = [&](const EdgeNode& n) {
    PositionAxisGainsOf<Interval> gc = n.g;
    for (int i = 0; i < 4; ++i) gain_at(gc, i) = Interval(gain_at(gc, i).mid());
    return position_v1(gc, Interval(n.e1.mid()), Interval(n.e2.mid())).hi();
  };
  const auto push = [&](EdgeNode n) {
    n.lo = position_v1(n.g, n.e1, n.e2).lo();
    out.upper = std::min(out.upper, centre_value(n));
    ++out.boxes;
    queue.push(std::move(n));
  };
  const Interval edge(-r_outer, r_outer), side(r_outer);
  push({side, edge, g, 0.0});
  push({edge, side, g, 0.0});
  while (true) {
    const EdgeNode top = queue.top();
    out.lower = top.lo;
    if (out.upper - out.lower <= relative_tolerance * std::abs(out.upper)) {
      out.converged = true;
      break;
    }
    if (out.boxes >= max_boxes) break;
    queue.pop();
    // Split the relatively widest of the edge coordinate (relative to 2R) and the gains
    // (relative to their midpoint).
    int split = -1;  // -1: the edge coordinate
    const bool along_e1 = top.e1.width() > 0.0;
    double widest = (along_e1 ? top.e1 : top.e2).width() / (2.0 * r_outer);
    PositionAxisGainsOf<Interval> gg = top.g;
    for (int i = 0; i < 4; ++i) {
      const Interval& x = gain_at(gg, i);
      const double rel = x.width() / std::abs(x.mid());
      if (rel > widest) {
        widest = rel;
        split = i;
      }
    }
    EdgeNode a = top, b = top;
    if (split < 0) {
      const Interval& span = along_e1 ? top.e1 : top.e2;
      const auto [lo, hi] = bisect(span);
      if (!(lo.width() > 0.0 && hi.width() > 0.0)) break;  // nothing left to split
      (along_e1 ? a.e1 : a.e2) = lo;
      (along_e1 ? b.e1 : b.e2) = hi;
    } else {
      const auto [lo, hi] = bisect(gain_at(gg, split));
      if (!(lo.width() > 0.0 && hi.width() > 0.0)) break;
      gain_at(a.g, split) = lo;
      gain_at(b.g, split) = hi;
    }
    push(std::move(a));
    push(std::move(b));
  }
  return out;
}

namespace {

/// The smallest X found by bisection with `outside(X)` true (outside is monotone: true for
/// every X above the extent), starting from `start` > 0.
template <class F>
double extent(double start, F outside) {
  double hi = start;
  for (int i = 0; i < 64 && !outside(hi); ++i) hi *= 2.0;
  if (!outside(hi)) return kInf;
  double lo = 0.0;
  for (int i = 0; i < kExtentBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (outside(mid)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace

double v1_dot_sup(const PositionAxisGains& g, double e1, double e2, double d_bound) {
  using std::atan;
  const double atan_s = atan(sliding_argument(g, e1, e2));
  const double atan_w = atan(velocity_argument(g, e2));
  const double q = position_law_q_given_atans(g, atan_s, atan_w);
  return std::max(position_v1_dot_disturbed_given_q(g, e2, q, atan_w, d_bound),
                  position_v1_dot_disturbed_given_q(g, e2, q, atan_w, -d_bound));
}

V1DotSupBounds v1_dot_sup_bounds(const PositionAxisGainsOf<Interval>& g, const Interval& atan_s,
                                 const Interval& e2, double d_bound) {
  using std::atan;
  const SearchGains<Interval> sg(g, Interval(d_bound));
  const auto [lo, hi] = q_exact_bounds(sg, e2, atan_s, atan(velocity_argument(g, e2)));
  return {lo, hi};
}

V1DecreaseThresholds v1_decrease_thresholds(const PositionAxisGainsOf<Interval>& g, double r_lo,
                                            double r_hi, double r_outer, double d_bound,
                                            const V1DecreaseSearch& search) {
  return search_thresholds(g, r_lo, r_hi, r_outer, Interval(d_bound), search);
}

double v1_dot_sup_on_annulus(const PositionAxisGains& g, double r, double r_outer, double d_bound) {
  // On the line x̃2 = ξ (ξ >= 0; (*) is even), q = m·atan(k·x̃1 + l·ξ) + n·atan(l·ξ) increases
  // with x̃1, and (*) is the larger over σ = ±1 of position_v1_dot_disturbed_given_q at
  // d = σ·D, for each σ a concave quadratic in q: its largest value over the q-interval of an
  // x̃1-interval is at the vertex σ·D/2 clipped to it. The annulus on the line is |x̃1| <= R
  // when ξ >= r, and r <= |x̃1| <= R otherwise.
  double best = -kInf;
  for (int i = 0; i <= kDoubleGridLines; ++i) {
    const double xi = r_outer * i / kDoubleGridLines;
    const double atan_w = std::atan(velocity_argument(g, xi));
    const auto q_at = [&](double e1) {
      return position_law_q_given_atans(g, std::atan(sliding_argument(g, e1, xi)), atan_w);
    };
    const auto line_max = [&](double e1_lo, double e1_hi) {
      const double qa = q_at(e1_lo), qb = q_at(e1_hi);
      for (const double sigma : {1.0, -1.0}) {
        const double d = sigma * d_bound;
        const double q = std::clamp(d / 2.0, qa, qb);
        best = std::max(best, position_v1_dot_disturbed_given_q(g, xi, q, atan_w, d));
      }
    };
    if (xi >= r) {
      line_max(-r_outer, r_outer);
    } else {
      line_max(-r_outer, -r);
      line_max(r, r_outer);
    }
  }
  return best;
}

std::map<std::string, double> v1_decrease_defaults() {
  const V1DecreaseDefaults d;
  return {{kV1DecreaseInnerRadiusKey, d.inner_radius},
          {kV1DecreaseOuterRadiusKey, d.outer_radius},
          {kV1DecreaseDisturbanceKey, d.disturbance_bound_m_s2}};
}

std::unique_ptr<Condition> make_v1_decrease_condition(const std::string& axis,
                                                      const V1DecreaseSearch& search) {
  if (axis != "x" && axis != "y" && axis != "z") {
    throw InvalidInput("v1-decrease: position axis \"" + axis + "\": must be x, y or z");
  }
  return std::make_unique<V1DecreaseCondition>(axis, search);
}

V1UltimateBound v1_ultimate_bound(const PositionAxisGainsOf<Interval>& g, double r,
                                  double r_outer) {
  V1UltimateBound u;
  u.r = r;
  // c_r: V1 over the r-square (Φ's interval form reaches the corner value: tight).
  u.level_inner = position_v1(g, Interval(-r, r), Interval(-r, r)).hi();
  // c_R: a certified lower bound of min V1 on the R-square's boundary, within
  // kBoundaryRelativeTolerance of the minimum (when the branch and bound converges).
  u.level_outer = v1_min_on_square_boundary(g, r_outer).lower;
  u.valid = u.level_inner < u.level_outer;
  if (!u.valid) return u;
  const double c = u.level_inner;
  // {V1 <= c} is convex, even and holds 0; V1 >= ½·k·x̃2², so |x̃2| <= sqrt(2c/k) on it. If V1 > c
  // on the whole line x̃1 = X (within that |x̃2| range), the set lies in |x̃1| < X.
  const double e2_cap = std::nextafter(std::sqrt(2.0 * c / g.k.lo()) * (1.0 + 1e-12), kInf);
  u.max_abs_e1_m = extent(std::max(r, 1e-9), [&](double x) {
    return v1_above_on_segment(g, Interval(x), Interval(-e2_cap, e2_cap), c);
  });
  if (!std::isfinite(u.max_abs_e1_m)) {
    u.valid = false;
    return u;
  }
  const double e1_cap = u.max_abs_e1_m;
  u.max_abs_e2_m_s = extent(std::max(r, 1e-9), [&](double y) {
    return v1_above_on_segment(g, Interval(-e1_cap, e1_cap), Interval(y), c);
  });
  return u;
}

}  // namespace qc
