// SPDX-License-Identifier: MIT
#include "certify/conditions.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

#include "certify/position_saturation.h"
#include "certify/v1_decrease.h"
#include "control/eso.h"
#include "core/error.h"
#include "core/mpfi_interval.h"
#include "loops/inner_loop_lyapunov.h"
#include "model/fal.h"

namespace qc {

namespace {

/// Illustrative defaults of theorem2-23 (the paper states neither M1 nor ζ0): M1 = 10 rad/s²,
/// ζ0 = 0.1 rad/s, for which (23) asks α1 >= 10/sqrt(0.1) ≈ 31.6 (σ1 = 0.5, δ2 = 0.01).
constexpr double kTheorem223DefaultM1 = 10.0;
constexpr double kTheorem223DefaultZeta0 = 0.1;
/// Illustrative defaults of v1-decrease (the paper gives no disturbance bound).
constexpr double kV1DecreaseDefaultInnerRadius = 1.0;
constexpr double kV1DecreaseDefaultOuterRadius = 20.0;
constexpr double kV1DecreaseDefaultDisturbance = 0.25;

const std::vector<std::string> kAttitudeAxes = {"roll", "pitch", "yaw"};

void check_attitude_axes(const ConditionSettings& s) {
  if (s.attitude_axes.empty()) throw InvalidInput("attitude axes: none given");
  for (const auto& a : s.attitude_axes) {
    if (std::find(kAttitudeAxes.begin(), kAttitudeAxes.end(), a) == kAttitudeAxes.end()) {
      throw InvalidInput("attitude axis \"" + a + "\": must be roll, pitch or yaw");
    }
  }
}

/// eso-condition: β2 > ¾·β1² on every configured axis.
class EsoConditionCondition : public TemplatedCondition<EsoConditionCondition> {
 public:
  explicit EsoConditionCondition(std::vector<std::string> axes) : axes_(std::move(axes)) {}
  std::string name() const override { return "eso-condition"; }
  std::string claim() const override {
    return "beta2 > (3/4) beta1^2: the sufficient condition for the ESO (16)-(17) quoted after "
           "(19) from [30]; a certificate says only that the quoted inequality holds on the box";
  }
  std::vector<ConditionInput> inputs() const override {
    std::vector<ConditionInput> in;
    for (const auto& a : axes_) {
      in.push_back({"attitude." + a + ".beta1", "1/s"});
      in.push_back({"attitude." + a + ".beta2", "rad^0.5/s^2.5"});
    }
    return in;
  }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m;
    for (const auto& a : axes_)
      m.push_back({"beta2_minus_bound_" + a, "beta2 - 0.75 beta1^2", true});
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    std::vector<S> out;
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      EsoGainsOf<S> g;
      g.beta1 = v[2 * i];
      g.beta2 = v[2 * i + 1];
      out.push_back(eso_condition_margin(g));
    }
    return out;
  }

 private:
  std::vector<std::string> axes_;
};

/// The largest power of two <= x (x > 0): scaling by it is exact in binary floating point.
double power_of_two_at_most(double x) {
  int exp = 0;
  std::frexp(x, &exp);  // x = f·2^exp, f in [0.5, 1)
  return std::ldexp(1.0, exp - 1);
}

/// Lower end of a scalar (the value of a double).
template <class S>
double lower(const S& x) {
  if constexpr (IntervalScalar<S>) {
    return x.lo();
  } else {
    return x;
  }
}

/// eso-linear-discrete: the forward-Euler ESO error map at period T in fal's linear region has
/// spectral radius < 1, by the Jury conditions on its characteristic polynomial
/// p(λ) = λ² - tr·λ + det:  1 - det > 0, 1 + det > 0, p(1) > 0, p(-1) > 0 (equivalent to
/// |det| < 1 and |tr| < 1 + det).
class EsoLinearDiscreteCondition : public TemplatedCondition<EsoLinearDiscreteCondition> {
 public:
  explicit EsoLinearDiscreteCondition(std::vector<std::string> axes) : axes_(std::move(axes)) {}
  std::string name() const override { return "eso-linear-discrete"; }
  std::string claim() const override {
    return "the ESO (16)-(17) as it runs (forward Euler at T) is stable in fal's linear region "
           "|e1| <= delta1: spectral radius of the error map (18)-(19) < 1 (Jury). A certificate "
           "covers small errors only (eso-discrete-roa goes beyond)";
  }
  std::vector<ConditionInput> inputs() const override {
    std::vector<ConditionInput> in{{"scenario.sample_period_s", "s"}};
    for (const auto& a : axes_) {
      in.push_back({"attitude." + a + ".beta1", "1/s"});
      in.push_back({"attitude." + a + ".beta2", "rad^0.5/s^2.5"});
      in.push_back({"attitude." + a + ".eso_alpha", "-"});
      in.push_back({"attitude." + a + ".delta1", "rad/s"});
    }
    return in;
  }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m;
    for (const auto& a : axes_) {
      m.push_back({"one_minus_det_" + a, "1 - det A", true});
      m.push_back({"one_plus_det_" + a, "1 + det A", true});
      m.push_back({"p_at_1_" + a, "p(1) = (1 - A00)(1 - A11) - A01 A10", true});
      m.push_back({"p_at_minus_1_" + a, "p(-1) = (1 + A00)(1 + A11) - A01 A10", true});
    }
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const S& t = v[0];
    std::vector<S> out;
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      EsoGainsOf<S> g;
      g.beta1 = v[1 + 4 * i];
      g.beta2 = v[2 + 4 * i];
      g.alpha = v[3 + 4 * i];
      g.delta1 = v[4 + 4 * i];
      const double delta_lo = lower(g.delta1);
      if (!(delta_lo > 0.0)) {
        // No linear region on this box (δ1 = 0 is in it): nothing to decide here.
        for (int k = 0; k < 4; ++k) out.push_back(undecided_margin<S>());
        continue;
      }
      // The map's matrix, column by column: the one error map (eso_error_euler_step, ω = 0)
      // evaluated on ε·(unit vector), divided by ε, with ε a power of two inside the linear
      // region for every δ1 of the box (so fal is linear there and the scaling is exact).
      const double eps = power_of_two_at_most(delta_lo);
      const S e(eps), zero(0.0), inv_eps(1.0 / eps);
      const auto c0 = eso_error_euler_step(g, t, e, zero, zero);
      const auto c1 = eso_error_euler_step(g, t, zero, e, zero);
      const S a00 = c0[0] * inv_eps, a10 = c0[1] * inv_eps;
      const S a01 = c1[0] * inv_eps, a11 = c1[1] * inv_eps;
      const S det = a00 * a11 - a01 * a10;
      out.push_back(S(1.0) - det);
      out.push_back(S(1.0) + det);
      out.push_back((S(1.0) - a00) * (S(1.0) - a11) - a01 * a10);
      out.push_back((S(1.0) + a00) * (S(1.0) + a11) - a01 * a10);
    }
    return out;
  }

 private:
  template <class S>
  static S undecided_margin() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if constexpr (std::is_same_v<S, Interval>) {
      return Interval(-kInf, kInf);
    } else if constexpr (std::is_same_v<S, MpfiInterval>) {
      return MpfiInterval(-kInf, kInf, MpfiInterval::kDoublePrecisionBits);
    } else {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  std::vector<std::string> axes_;
};

/// theorem2-23: condition (23), α1·fal(ζ0, σ1, δ2) >= M1, with M1 and ζ0 given (condition
/// keys). δ2 and σ1 are fixed values (the interval fal of core/interval.h takes them as doubles).
class Theorem223Condition : public TemplatedCondition<Theorem223Condition> {
 public:
  explicit Theorem223Condition(std::string axis) : axis_(std::move(axis)) {}
  std::string name() const override { return "theorem2-23"; }
  std::string claim() const override {
    return "condition (23) of Theorem 2: alpha1 fal(zeta0, sigma1, delta2) >= M1, with M1 (the "
           "bound on |v' + beta1 e1|) and zeta0 GIVEN as theorem2_23.m1 and "
           "theorem2_23.zeta0_rad_s; a certificate relative to a given M1 is not a certificate "
           "of the loop (M1 is not derived here)";
  }
  std::vector<ConditionInput> inputs() const override {
    return {{"attitude." + axis_ + ".alpha1", "(rad/s)^(1-sigma1)/s"},
            {"attitude." + axis_ + ".sigma1", "-"},
            {"attitude." + axis_ + ".delta2", "rad/s"},
            {"theorem2_23.m1", "rad/s^2"},
            {"theorem2_23.zeta0_rad_s", "rad/s"}};
  }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"alpha1_fal_zeta0_minus_m1", "alpha1 fal(zeta0, sigma1, delta2) - M1", false}};
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const double sigma1 = fixed_input_value(v[1], name(), "attitude." + axis_ + ".sigma1");
    const double delta2 = fixed_input_value(v[2], name(), "attitude." + axis_ + ".delta2");
    return {condition23_margin(NlsefGainsOf<S>{v[0], S(sigma1), S(delta2)}, v[3], v[4])};
  }

 private:
  std::string axis_;
};

/// The 2×2 linear-region error map A of the forward-Euler ESO, from the one error map
/// (eso_error_euler_step, ω = 0) on ε·(unit vectors) / ε as in eso-linear-discrete.
template <class S>
std::array<std::array<S, 2>, 2> linear_region_map(const EsoGainsOf<S>& g, const S& t) {
  const double eps = power_of_two_at_most(lower(g.delta1));
  const S e(eps), zero(0.0), inv_eps(1.0 / eps);
  const auto c0 = eso_error_euler_step(g, t, e, zero, zero);
  const auto c1 = eso_error_euler_step(g, t, zero, e, zero);
  return {{{S(c0[0] * inv_eps), S(c1[0] * inv_eps)}, {S(c0[1] * inv_eps), S(c1[1] * inv_eps)}}};
}

/// eso-discrete-roa: with ω = 0, V(e) = eᵀPe (P from AᵀPA - P = -Q of the linear-region map A,
/// Q = diag(1, T²)) decreases along the nonlinear forward-Euler error map:
/// ΔV = V(e + T·d) - V(e) = 2T·eᵀPd + T²·dᵀPd < 0 with d = eso_error_rhs(e, ω = 0). The box
/// dimensions are the errors (eso_discrete_roa.e1_rad_s, eso_discrete_roa.e2_rad_s2); the
/// gains and T are fixed values. Boxes inside fal's linear strip |e1| <= δ1 are certified by
/// the linear argument (ΔV = eᵀ(AᵀPA - P)e < 0, with AᵀPA - P ≺ 0 and P ≻ 0 checked in
/// interval arithmetic). The summary's certified_level c* is the largest c such that every
/// leaf meeting {V < c} is certified and inside the box: {V < c*} is then a certified region
/// of attraction of e = 0 (forward invariant, V strictly decreasing).
class EsoDiscreteRoaCondition : public TemplatedCondition<EsoDiscreteRoaCondition> {
 public:
  explicit EsoDiscreteRoaCondition(std::string axis) : axis_(std::move(axis)) {}
  std::string name() const override { return "eso-discrete-roa"; }
  std::string claim() const override {
    return "the discrete ESO error map (omega = 0, forward Euler at T, nonlinear fal) converges "
           "to 0 from the certified sublevel set {V < c*} of the quadratic Lyapunov function of "
           "its linear part; says nothing for omega != 0";
  }
  std::vector<ConditionInput> inputs() const override {
    return {{"scenario.sample_period_s", "s"},
            {"attitude." + axis_ + ".beta1", "1/s"},
            {"attitude." + axis_ + ".beta2", "rad^0.5/s^2.5"},
            {"attitude." + axis_ + ".eso_alpha", "-"},
            {"attitude." + axis_ + ".delta1", "rad/s"},
            {"eso_discrete_roa.e1_rad_s", "rad/s"},
            {"eso_discrete_roa.e2_rad_s2", "rad/s^2"}};
  }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"minus_delta_v", "V(e) - V(F(e))", true}};
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const auto g = gains(v);
    const auto p = lyapunov_matrix(point_gains(v), point_value(v[0]));
    if (!p) return {nan_like<S>()};
    const S& e1 = v[5];
    const S& e2 = v[6];
    const auto d = eso_error_rhs(g, e1, e2, S(0.0));
    const S& t = v[0];
    const S pd0 = S((*p)[0]) * d[0] + S((*p)[1]) * d[1];
    const S pd1 = S((*p)[1]) * d[0] + S((*p)[2]) * d[1];
    const S delta_v = 2.0 * t * (e1 * pd0 + e2 * pd1) + square(t) * (d[0] * pd0 + d[1] * pd1);
    return {-delta_v};
  }
  BoxDecision decide(const std::vector<Interval>& v) const override { return decide_impl(v); }
  BoxDecision decide(const std::vector<MpfiInterval>& v) const override { return decide_impl(v); }

 private:
  template <IntervalScalar I>
  BoxDecision decide_impl(const std::vector<I>& v) const {
    const auto pg = point_gains(v);
    const double t = point_value(v[0]);
    const auto p = lyapunov_matrix(pg, t);
    BoxDecision d;
    if (!p || !linear_argument_holds(v, *p)) {
      d.margins = {Interval(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity())};
      d.worst_margin_lo = -std::numeric_limits<double>::infinity();
      return d;  // undecided: no quadratic Lyapunov function of the linear part
    }
    const double delta = pg.delta1;
    if (v[5].lo() >= -delta && v[5].hi() <= delta) {
      d.verdict = Verdict::kCertified;  // the linear strip: exact linear decrease
      d.margins = {Interval(0.0)};
      d.worst_margin_lo = 0.0;
      return d;
    }
    std::vector<Interval> m;
    for (const auto& x : evaluate(v)) m.push_back(to_interval(x));
    return decide_from_margins(m, margin_specs());
  }
  static Interval to_interval(const Interval& x) { return x; }
  static Interval to_interval(const MpfiInterval& x) { return x.to_interval(); }

 public:
  std::map<std::string, double> summarize(const std::vector<std::vector<Interval>>& values,
                                          const std::vector<Verdict>& verdicts,
                                          const std::vector<bool>& touches) const override {
    if (values.empty()) return {};
    const auto pg = point_gains(values[0]);
    const double t = point_value(values[0][0]);
    const auto p = lyapunov_matrix(pg, t);
    std::map<std::string, double> out;
    out["linear_part_schur_stable"] = p && linear_argument_holds(values[0], *p) ? 1.0 : 0.0;
    if (out["linear_part_schur_stable"] == 0.0) return out;
    double level = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (verdicts[i] == Verdict::kCertified && !touches[i]) continue;
      const Interval& e1 = values[i][5];
      const Interval& e2 = values[i][6];
      // V = p00·(e1 + (p01/p00)·e2)² + (p11 - p01²/p00)·e2² (completed square: both terms
      // are enclosed from below by >= 0, without the cross term's dependency problem).
      const Interval p00((*p)[0]), p01((*p)[1]), p11((*p)[2]);
      const Interval vlo =
          p00 * square(e1 + (p01 / p00) * e2) + (p11 - square(p01) / p00) * square(e2);
      level = std::min(level, std::max(0.0, vlo.lo()));
    }
    out["P00"] = (*p)[0];
    out["P01"] = (*p)[1];
    out["P11"] = (*p)[2];
    out["certified_level"] = level;
    // Extent of {V < c}: |e1| < sqrt(c·(P⁻¹)00), |e2| < sqrt(c·(P⁻¹)11).
    const double det = (*p)[0] * (*p)[2] - (*p)[1] * (*p)[1];
    out["certified_max_abs_e1_rad_s"] = std::sqrt(level * (*p)[2] / det);
    out["certified_max_abs_e2_rad_s2"] = std::sqrt(level * (*p)[0] / det);
    return out;
  }

 private:
  template <class S>
  EsoGainsOf<S> gains(const std::vector<S>& v) const {
    EsoGainsOf<S> g;
    g.beta1 = v[1];
    g.beta2 = v[2];
    g.alpha = v[3];
    g.delta1 = v[4];
    return g;
  }
  static double point_value(double x) { return x; }
  template <IntervalScalar I>
  static double point_value(const I& x) {
    if (!x.degenerate()) {
      throw InvalidInput("eso-discrete-roa: the gains, delta1 and T must be fixed values");
    }
    return x.lo();
  }
  template <class S>
  EsoGains point_gains(const std::vector<S>& v) const {
    EsoGains g;
    g.beta1 = point_value(v[1]);
    g.beta2 = point_value(v[2]);
    g.alpha = point_value(v[3]);
    g.delta1 = point_value(v[4]);
    if (!(g.delta1 > 0.0)) throw InvalidInput("eso-discrete-roa: delta1 must be > 0");
    return g;
  }
  template <class S>
  static S nan_like() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if constexpr (std::is_same_v<S, double>) {
      return std::numeric_limits<double>::quiet_NaN();
    } else if constexpr (std::is_same_v<S, Interval>) {
      return Interval(-kInf, kInf);
    } else {
      return MpfiInterval(-kInf, kInf, MpfiInterval::kDoublePrecisionBits);
    }
  }
  /// P = [p00, p01, p11] solving AᵀPA - P = -diag(1, T²) in double, or nothing if A is not
  /// Schur stable (then no positive definite solution exists).
  static std::optional<std::array<double, 3>> lyapunov_matrix(const EsoGains& g, double t) {
    const auto m = linear_region_map(g, t);
    const double a = m[0][0], b = m[0][1], c = m[1][0], dd = m[1][1];
    const double tr = a + dd, det = a * dd - b * c;
    if (!(std::abs(det) < 1.0 && std::abs(tr) < 1.0 + det)) return std::nullopt;
    Eigen::Matrix3d k;
    k << a * a - 1.0, 2.0 * a * c, c * c, a * b, a * dd + b * c - 1.0, c * dd, b * b, 2.0 * b * dd,
        dd * dd - 1.0;
    const Eigen::Vector3d rhs(-1.0, 0.0, -t * t);
    const Eigen::Vector3d p = k.fullPivLu().solve(rhs);
    return std::array<double, 3>{p[0], p[1], p[2]};
  }
  /// P ≻ 0 and AᵀPA - P ≺ 0, in interval arithmetic with A from the one error map.
  template <IntervalScalar I>
  static bool linear_argument_holds(const std::vector<I>& v, const std::array<double, 3>& pd) {
    EsoGainsOf<I> g;
    g.beta1 = v[1];
    g.beta2 = v[2];
    g.alpha = v[3];
    g.delta1 = v[4];
    const auto a = linear_region_map(g, v[0]);
    const I p00(pd[0]), p01(pd[1]), p11(pd[2]);
    if (!(p00.lo() > 0.0 && (p00 * p11 - square(p01)).lo() > 0.0)) return false;
    // M = AᵀPA - P, entries m00, m01, m11.
    const I pa00 = p00 * a[0][0] + p01 * a[1][0], pa01 = p00 * a[0][1] + p01 * a[1][1];
    const I pa10 = p01 * a[0][0] + p11 * a[1][0], pa11 = p01 * a[0][1] + p11 * a[1][1];
    const I m00 = a[0][0] * pa00 + a[1][0] * pa10 - p00;
    const I m01 = a[0][0] * pa01 + a[1][0] * pa11 - p01;
    const I m11 = a[0][1] * pa01 + a[1][1] * pa11 - p11;
    return m00.hi() < 0.0 && (m00 * m11 - square(m01)).lo() > 0.0;
  }
  std::string axis_;
};

}  // namespace

std::vector<std::string> condition_names() {
  return {"eso-linear-discrete", "eso-discrete-roa",    "eso-condition",
          "theorem2-23",         "position-saturation", "v1-decrease"};
}

std::unique_ptr<Condition> make_condition(const std::string& name, const ConditionSettings& s) {
  if (name == "eso-linear-discrete") {
    check_attitude_axes(s);
    return std::make_unique<EsoLinearDiscreteCondition>(s.attitude_axes);
  }
  if (name == "eso-discrete-roa") {
    check_attitude_axes(s);
    if (s.attitude_axes.size() != 1) {
      throw InvalidInput("eso-discrete-roa: give exactly one attitude axis (attitude_axes)");
    }
    return std::make_unique<EsoDiscreteRoaCondition>(s.attitude_axes[0]);
  }
  if (name == "theorem2-23") {
    check_attitude_axes(s);
    if (s.attitude_axes.size() != 1) {
      throw InvalidInput("theorem2-23: give exactly one attitude axis (attitude_axes)");
    }
    return std::make_unique<Theorem223Condition>(s.attitude_axes[0]);
  }
  if (name == "eso-condition") {
    check_attitude_axes(s);
    return std::make_unique<EsoConditionCondition>(s.attitude_axes);
  }
  if (name == "position-saturation") return make_position_saturation_condition();
  if (name == "v1-decrease") return make_v1_decrease_condition(s.position_axis);
  std::string known;
  for (const auto& n : condition_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("condition \"" + name + "\": unknown (known: " + known + ")");
}

std::map<std::string, double> condition_defaults(const std::string& name) {
  if (name == "eso-discrete-roa") {
    return {{"eso_discrete_roa.e1_rad_s", 0.0}, {"eso_discrete_roa.e2_rad_s2", 0.0}};
  }
  if (name == "position-saturation") return position_saturation_defaults();
  if (name == "theorem2-23") {
    // Not the paper's values (it gives neither): an illustrative M1 and ζ0, to be overridden.
    return {{"theorem2_23.m1", kTheorem223DefaultM1},
            {"theorem2_23.zeta0_rad_s", kTheorem223DefaultZeta0}};
  }
  if (name == "v1-decrease") {
    // Illustrative (the paper states no disturbance bound): D = 0.25 m/s², the annulus
    // 1 <= max(|x~1|, |x~2|) <= 20.
    return {{kV1DecreaseInnerRadiusKey, kV1DecreaseDefaultInnerRadius},
            {kV1DecreaseOuterRadiusKey, kV1DecreaseDefaultOuterRadius},
            {kV1DecreaseDisturbanceKey, kV1DecreaseDefaultDisturbance}};
  }
  return {};
}

}  // namespace qc
