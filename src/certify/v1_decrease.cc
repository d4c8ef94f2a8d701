// SPDX-License-Identifier: MIT
#include "certify/v1_decrease.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "control/error_systems.h"
#include "core/error.h"
#include "core/format.h"
#include "core/mpfi_interval.h"
#include "lyapunov/position_lyapunov.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Points per side of the grid of the double (reporting-only) evaluation of the margin.
constexpr int kDoubleGridPoints = 129;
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

/// An upper bound of (*) that is exact in q = m·atan s + n·atan w. With ∂V1/∂x̃2 = l·q + k·x̃2
/// (position_v1_gradient_given_atans) the closed form of V1'_0 is -l·q² - k·n·|x̃2|·|atan w|, so
///   (*) = max over σ = ±1 of  l·(-q² + σ·D·q) + σ·D·k·x̃2 - k·n·|x̃2|·|atan w|.
/// Over a box, q ranges over an interval Q and -q² + σ·D·q is concave with its vertex at
/// σ·D/2: its maximum over Q is at the vertex clipped to Q (exact), evaluated in interval
/// arithmetic. Across the sliding line s = 0, where Q is wide, this is much tighter than the
/// plain interval evaluation (which maximises -l·q² and l·|q|·D at different q).
template <class I>
double q_exact_upper_bound(const PositionAxisGainsOf<I>& g, const I& e2, const I& atan_s,
                           const I& atan_w, const I& d_bound) {
  using std::abs;
  const I q = g.m * atan_s + g.n * atan_w;
  const I damping = g.k * g.n * (abs(e2) * abs(atan_w));
  const double d = d_bound.lo();  // a fixed value (checked by the caller)
  double best = -kInf;
  for (const double sigma : {1.0, -1.0}) {
    const double vertex = std::clamp(sigma * d / 2.0, q.lo(), q.hi());
    const I qv = make_like(q, vertex, vertex);
    const I h = -square(qv) + sigma * d_bound * qv;  // max over Q of -q² + σ·D·q
    const I u = g.l * h + sigma * d_bound * g.k * e2 - damping;
    best = std::max(best, u.hi());
  }
  return best;
}

/// Bounds of (*) (file comment of v1_decrease.h) over states e1, e2 and gains g.
template <class I>
V1DotSupBounds sup_bounds(const PositionAxisGainsOf<I>& g, const I& e1, const I& e2,
                          const I& d_bound) {
  using std::abs;
  using std::atan;
  const I atan_s = atan(sliding_argument(g, e1, e2));
  const I atan_w = atan(velocity_argument(g, e2));
  const auto grad = position_v1_gradient_given_atans(g, e2, atan_s, atan_w);
  const I push = d_bound * abs(grad[1]);  // sup over |d| <= D of d·∂V1/∂x̃2
  const I closed = position_v1_dot_closed_form_given_atan(g, e2, atan_s, atan_w) + push;
  const double hi = std::min(closed.hi(), q_exact_upper_bound(g, e2, atan_s, atan_w, d_bound));
  if (hi < 0.0 || closed.lo() >= 0.0) return {closed.lo(), hi};  // decided without ∇V1·f
  const PositionErrorSystem<I> system{g, I(0.0)};
  const std::array<I, 2> x{e1, e2};
  std::array<I, 2> f{I(0.0), I(0.0)};
  system(x, f, 0.0);
  const I along = grad[0] * f[0] + grad[1] * f[1] + push;
  return {std::max(closed.lo(), along.lo()), std::min(hi, along.hi())};
}

struct StateBox {
  double x1_lo, x1_hi, x2_lo, x2_hi;
  double sup_norm() const {
    return std::max(std::max(std::fabs(x1_lo), std::fabs(x1_hi)),
                    std::max(std::fabs(x2_lo), std::fabs(x2_hi)));
  }
  double width() const { return std::max(x1_hi - x1_lo, x2_hi - x2_lo); }
  /// The two halves across the wider side (x̃1 on ties), in a fixed order.
  std::pair<StateBox, StateBox> split() const {
    StateBox a = *this, b = *this;
    if (x1_hi - x1_lo >= x2_hi - x2_lo) {
      const double c = 0.5 * (x1_lo + x1_hi);
      a.x1_hi = c;
      b.x1_lo = c;
    } else {
      const double c = 0.5 * (x2_lo + x2_hi);
      a.x2_hi = c;
      b.x2_lo = c;
    }
    return {a, b};
  }
  /// The corner farthest from the origin in max-norm (x̃1 >= 0 here), fixed by the box alone.
  std::pair<double, double> far_corner() const {
    return {std::fabs(x1_hi) >= std::fabs(x1_lo) ? x1_hi : x1_lo,
            std::fabs(x2_hi) >= std::fabs(x2_lo) ? x2_hi : x2_lo};
  }
};

/// The outcome of the inner search.
struct InnerResult {
  Verdict verdict = Verdict::kUndecided;
  double worst_hi = -kInf;   ///< largest upper bound of (*) over the certifying boxes
  double witness_lo = kInf;  ///< lower bound of (*) at the falsifying state
};

template <class I>
InnerResult search_states(const PositionAxisGainsOf<I>& g, const I& r, double r_outer,
                          const I& d_bound, const V1DecreaseSearch& search) {
  const double min_width = r_outer * search.min_state_width_fraction;
  InnerResult out;
  const auto eval = [&](const StateBox& b) {
    return sup_bounds(g, make_like(r, b.x1_lo, b.x1_hi), make_like(r, b.x2_lo, b.x2_hi), d_bound);
  };
  // Phase 1, certify: cover the half-annulus x̃1 >= 0, r.lo <= max-norm <= R.
  {
    const double rl = r.lo();
    std::vector<StateBox> stack;
    if (rl > 0.0) {
      stack.push_back({0.0, rl, -r_outer, -rl});
      stack.push_back({0.0, rl, rl, r_outer});
    }
    stack.push_back({rl, r_outer, -r_outer, r_outer});
    long evaluated = 0;
    bool certified = true;
    double worst = -kInf;
    while (!stack.empty()) {
      const StateBox b = stack.back();
      stack.pop_back();
      if (++evaluated > search.max_state_boxes) {
        certified = false;
        break;
      }
      const V1DotSupBounds e = eval(b);
      if (e.hi < 0.0) {
        worst = std::max(worst, e.hi);
        continue;
      }
      if (e.lo >= 0.0 || b.width() <= min_width) {
        certified = false;
        break;
      }
      const auto [a, c] = b.split();
      stack.push_back(c);
      stack.push_back(a);
    }
    if (certified) {
      out.verdict = Verdict::kCertified;
      out.worst_hi = worst;
      return out;
    }
  }
  // Phase 2, falsify: a state of max-norm >= r.hi where (*) >= 0 for every gain of the box.
  // The bisection of the half-square does not depend on the gains or on r (file comment).
  const double rh = r.hi();
  std::vector<StateBox> stack{{0.0, r_outer, -r_outer, r_outer}};
  long evaluated = 0;
  while (!stack.empty() && evaluated < search.max_state_boxes) {
    const StateBox b = stack.back();
    stack.pop_back();
    if (b.sup_norm() < rh) continue;  // no state of the annulus of every r of the box
    ++evaluated;
    const V1DotSupBounds e = eval(b);
    if (e.hi < 0.0) continue;  // V1' < 0 on the whole state box: no witness here
    const auto [c1, c2] = b.far_corner();
    if (e.lo >= 0.0) {  // every state of the box fails, the far corner (norm >= r.hi) too
      out.verdict = Verdict::kFalsified;
      out.witness_lo = e.lo;
      return out;
    }
    if (b.width() <= min_width) {
      const V1DotSupBounds p = eval({c1, c1, c2, c2});
      if (p.lo >= 0.0) {
        out.verdict = Verdict::kFalsified;
        out.witness_lo = p.lo;
        return out;
      }
      continue;
    }
    const auto [a, c] = b.split();
    stack.push_back(c);
    stack.push_back(a);
  }
  return out;
}

class V1DecreaseCondition : public Condition {
 public:
  V1DecreaseCondition(std::string axis, V1DecreaseSearch search)
      : axis_(std::move(axis)), search_(search) {}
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
  std::vector<ConditionInput> inputs() const override {
    const std::string p = "position." + axis_ + ".";
    return {{p + "m", "m/s^2"},
            {p + "n", "m/s^2"},
            {p + "k", "1/m"},
            {p + "l", "s/m"},
            {kV1DecreaseInnerRadiusKey, "max(m, m/s)"},
            {kV1DecreaseOuterRadiusKey, "max(m, m/s)"},
            {kV1DecreaseDisturbanceKey, "m/s^2"}};
  }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"minus_sup_v1dot", "-sup over the annulus and |d| <= D of V1'", true}};
  }
  void check_values(const std::vector<Interval>& v) const override {
    const auto in = inputs();
    for (std::size_t i = 0; i < 4; ++i) {
      if (!(v[i].lo() > 0.0)) {
        throw InvalidInput("v1-decrease: " + in[i].key + " = " + range_text(v[i]) +
                           ": must be > 0 (Theorem 1's hypothesis)");
      }
    }
    const Interval& d = v[6];
    if (!d.degenerate()) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseDisturbanceKey + " = " +
                         range_text(d) + ": must be a fixed value, not a range");
    }
    if (!(d.lo() >= 0.0)) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseDisturbanceKey + " = " +
                         format_number(d.lo()) + ": must be >= 0 (the bound D on |d|)");
    }
    const Interval& ro = v[5];
    if (!ro.degenerate()) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseOuterRadiusKey + " = " +
                         range_text(ro) + ": must be a fixed value, not a range");
    }
    if (!(ro.lo() > 0.0)) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseOuterRadiusKey + " = " +
                         format_number(ro.lo()) + ": must be > 0");
    }
    const Interval& r = v[4];
    if (!(r.lo() >= 0.0 && r.hi() < ro.lo())) {
      throw InvalidInput(std::string("v1-decrease: ") + kV1DecreaseInnerRadiusKey + " = " +
                         range_text(r) + ": must lie in [0, " + kV1DecreaseOuterRadiusKey +
                         ") = [0, " + format_number(ro.lo()) + ")");
    }
  }
  std::vector<double> evaluate(const std::vector<double>& v) const override {
    // A grid estimate of the margin (reports only): -max of (*) over grid points of the
    // half-annulus.
    const PositionAxisGains g{v[0], v[1], v[2], v[3]};
    const double r = v[4], big_r = v[5], d = v[6];
    double worst = -kInf;
    for (int i = 0; i < kDoubleGridPoints; ++i) {
      const double x1 = big_r * i / (kDoubleGridPoints - 1);
      for (int j = 0; j < 2 * kDoubleGridPoints - 1; ++j) {
        const double x2 = -big_r + big_r * j / (kDoubleGridPoints - 1);
        if (std::max(x1, std::fabs(x2)) < r) continue;
        worst = std::max(worst, v1_dot_sup(g, x1, x2, d));
      }
    }
    return {-worst};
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
      if (best == values.size() || values[i][4].lo() < values[best][4].lo()) best = i;
    }
    if (best == values.size()) return out;
    const auto& b = values[best];
    const PositionAxisGainsOf<Interval> g{b[0], b[1], b[2], b[3]};
    const V1UltimateBound u = v1_ultimate_bound(g, b[4].lo(), b[5].lo());
    out["smallest_certified_r"] = u.r;
    out["smallest_certified_r_at_k_lo"] = b[2].lo();
    out["smallest_certified_r_at_k_hi"] = b[2].hi();
    out["smallest_certified_r_at_l_lo"] = b[3].lo();
    out["smallest_certified_r_at_l_hi"] = b[3].hi();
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
  template <IntervalScalar I>
  BoxDecision decide_impl(const std::vector<I>& v) const {
    const PositionAxisGainsOf<I> g{v[0], v[1], v[2], v[3]};
    const double r_outer = fixed_input_value(v[5], name(), kV1DecreaseOuterRadiusKey);
    fixed_input_value(v[6], name(), kV1DecreaseDisturbanceKey);
    if (!(v[4].lo() >= 0.0 && v[4].hi() < r_outer) ||
        !(v[0].lo() > 0.0 && v[1].lo() > 0.0 && v[2].lo() > 0.0 && v[3].lo() > 0.0)) {
      throw InvalidInput("v1-decrease: need 0 <= r < r_outer and gains > 0 on every box");
    }
    InnerResult inner = search_states(g, v[4], r_outer, v[6], search_);
    if constexpr (std::is_same_v<I, Interval>) {
      // The branch and bound checks a falsified box's midpoint (region.h): keep a box
      // falsified only if its midpoint is falsified by this same search, so the two agree.
      const bool is_point =
          std::all_of(v.begin(), v.end(), [](const I& x) { return x.degenerate(); });
      if (inner.verdict == Verdict::kFalsified && !is_point) {
        std::vector<Interval> mid;
        for (const auto& x : v) mid.emplace_back(x.mid());
        if (decide_impl(mid).verdict != Verdict::kFalsified) inner = InnerResult{};
      }
    }
    BoxDecision d;
    d.verdict = inner.verdict;
    switch (inner.verdict) {
      case Verdict::kCertified:
        // -sup (*) over the annulus lies in [-max hi, ...]; its upper end is not tracked.
        d.margins = {Interval(-inner.worst_hi, kInf)};
        break;
      case Verdict::kFalsified:
        d.margins = {Interval(-kInf, -inner.witness_lo)};
        break;
      default:
        d.margins = {Interval(-kInf, kInf)};
        break;
    }
    d.worst_margin_lo = d.margins[0].lo();
    return d;
  }

  std::string axis_;
  V1DecreaseSearch search_;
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

/// Lower bound of V1 over a segment (min over kLinePieces pieces of the interval lower bound).
double v1_min_on_segment(const PositionAxisGainsOf<Interval>& g, const Interval& e1,
                         const Interval& e2) {
  const bool along_e1 = e1.width() > 0.0;
  const Interval& span = along_e1 ? e1 : e2;
  double lo_min = kInf;
  for (int i = 0; i < kLinePieces; ++i) {
    const double a = span.lo() + span.width() * i / kLinePieces;
    const double b =
        i + 1 == kLinePieces ? span.hi() : span.lo() + span.width() * (i + 1) / kLinePieces;
    const Interval piece(std::min(a, b), std::max(a, b));
    lo_min = std::min(lo_min, position_v1(g, along_e1 ? piece : e1, along_e1 ? e2 : piece).lo());
  }
  return lo_min;
}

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
  const auto grad = position_v1_gradient_given_atans(g, e2, atan_s, atan_w);
  return position_v1_dot_closed_form_given_atan(g, e2, atan_s, atan_w) +
         d_bound * std::fabs(grad[1]);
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
  // c_R: V1 on the R-square's boundary; V1 is even, so two of the four edges suffice.
  const Interval edge(-r_outer, r_outer), big(r_outer);
  u.level_outer = std::min(v1_min_on_segment(g, big, edge), v1_min_on_segment(g, edge, big));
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
