// SPDX-License-Identifier: MIT
#include "certify/eso_conditions.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

#include "certify/condition_inputs.h"
#include "control/eso.h"
#include "core/error.h"
#include "core/mpfi_interval.h"

namespace qc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

/// A margin that decides nothing: NaN on double, the whole line on an interval scalar.
template <class S>
S unknown_margin() {
  if constexpr (std::is_same_v<S, Interval>) {
    return Interval(-kInf, kInf);
  } else if constexpr (std::is_same_v<S, MpfiInterval>) {
    return MpfiInterval(-kInf, kInf, MpfiInterval::kDoublePrecisionBits);
  } else {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// The 2×2 linear-region error map A of the forward-Euler ESO: the one error map
/// (eso_error_euler_step, ω = 0) evaluated on ε·(unit vector), divided by ε, column by column,
/// with ε a power of two inside the linear region for every δ1 of the box (so fal is linear
/// there and the scaling is exact). Needs δ1 > 0 on the whole box.
template <class S>
std::array<std::array<S, 2>, 2> linear_region_map(const EsoGainsOf<S>& g, const S& t) {
  const double eps = power_of_two_at_most(lower(g.delta1));
  const S e(eps), zero(0.0), inv_eps(1.0 / eps);
  const auto c0 = eso_error_euler_step(g, t, e, zero, zero);
  const auto c1 = eso_error_euler_step(g, t, zero, e, zero);
  return {{{S(c0[0] * inv_eps), S(c1[0] * inv_eps)}, {S(c0[1] * inv_eps), S(c1[1] * inv_eps)}}};
}

/// eso-condition: β2 > ¾·β1² on every configured axis.
class EsoConditionCondition : public TemplatedCondition<EsoConditionCondition> {
 public:
  explicit EsoConditionCondition(const std::vector<std::string>& axes) : axes_(axes) {
    for (const auto& a : axes_)
      gains_.push_back(EsoGainSlots::declare(in_, a, EsoGainInputs::kBetas));
  }
  std::string name() const override { return "eso-condition"; }
  std::string claim() const override {
    return "beta2 > (3/4) beta1^2: the sufficient condition for the ESO (16)-(17) quoted after "
           "(19) from [30]; a certificate says only that the quoted inequality holds on the box";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    std::vector<MarginSpec> m;
    for (const auto& a : axes_)
      m.push_back({"beta2_minus_bound_" + a, "beta2 - 0.75 beta1^2", true});
    return m;
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    std::vector<S> out;
    for (const auto& axis : gains_) out.push_back(eso_condition_margin(axis.read(in)));
    return out;
  }

 private:
  std::vector<std::string> axes_;
  InputList in_;
  std::vector<EsoGainSlots> gains_;  ///< per axis of axes_
};

/// eso-linear-discrete: the forward-Euler ESO error map at period T in fal's linear region has
/// spectral radius < 1, by the Jury conditions on its characteristic polynomial
/// p(λ) = λ² - tr·λ + det:  1 - det > 0, 1 + det > 0, p(1) > 0, p(-1) > 0 (equivalent to
/// |det| < 1 and |tr| < 1 + det).
class EsoLinearDiscreteCondition : public TemplatedCondition<EsoLinearDiscreteCondition> {
 public:
  explicit EsoLinearDiscreteCondition(const std::vector<std::string>& axes)
      : axes_(axes), period_(in_.scenario_key(kSamplePeriodKey, "s")) {
    for (const auto& a : axes_)
      gains_.push_back(EsoGainSlots::declare(in_, a, EsoGainInputs::kAll));
  }
  std::string name() const override { return "eso-linear-discrete"; }
  std::string claim() const override {
    return "the ESO (16)-(17) as it runs (forward Euler at T) is stable in fal's linear region "
           "|e1| <= delta1: spectral radius of the error map (18)-(19) < 1 (Jury). A certificate "
           "covers small errors only (eso-discrete-roa goes beyond)";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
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
    const InputValues<S> in(v);
    const S& t = in[period_];
    std::vector<S> out;
    for (const auto& axis : gains_) {
      const EsoGainsOf<S> g = axis.read(in);
      if (!(lower(g.delta1) > 0.0)) {
        // No linear region on this box (δ1 = 0 is in it): nothing to decide here.
        for (int k = 0; k < 4; ++k) out.push_back(unknown_margin<S>());
        continue;
      }
      const auto a = linear_region_map(g, t);
      const S det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
      out.push_back(S(1.0) - det);
      out.push_back(S(1.0) + det);
      out.push_back((S(1.0) - a[0][0]) * (S(1.0) - a[1][1]) - a[0][1] * a[1][0]);
      out.push_back((S(1.0) + a[0][0]) * (S(1.0) + a[1][1]) - a[0][1] * a[1][0]);
    }
    return out;
  }

 private:
  std::vector<std::string> axes_;
  InputList in_;
  InputSlot period_;
  std::vector<EsoGainSlots> gains_;  ///< per axis of axes_
};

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
  explicit EsoDiscreteRoaCondition(const std::string& axis)
      : period_(in_.scenario_key(kSamplePeriodKey, "s")),
        gains_(EsoGainSlots::declare(in_, axis, EsoGainInputs::kAll)),
        e1_(in_.condition_key(kEsoDiscreteRoaE1Key, "rad/s")),
        e2_(in_.condition_key(kEsoDiscreteRoaE2Key, "rad/s^2")) {}
  std::string name() const override { return "eso-discrete-roa"; }
  std::string claim() const override {
    return "the discrete ESO error map (omega = 0, forward Euler at T, nonlinear fal) converges "
           "to 0 from the certified sublevel set {V < c*} of the quadratic Lyapunov function of "
           "its linear part; says nothing for omega != 0";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"minus_delta_v", "V(e) - V(F(e))", true}};
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    const auto g = gains_.read(in);
    const S& t = in[period_];
    const auto p = lyapunov_matrix(point_gains(g), point_value(t));
    if (!p) return {unknown_margin<S>()};
    const S& e1 = in[e1_];
    const S& e2 = in[e2_];
    const auto d = eso_error_rhs(g, e1, e2, S(0.0));
    const S pd0 = S((*p)[0]) * d[0] + S((*p)[1]) * d[1];
    const S pd1 = S((*p)[1]) * d[0] + S((*p)[2]) * d[1];
    const S delta_v = 2.0 * t * (e1 * pd0 + e2 * pd1) + square(t) * (d[0] * pd0 + d[1] * pd1);
    return {-delta_v};
  }
  BoxDecision decide(const std::vector<Interval>& v) const override { return decide_impl(v); }
  BoxDecision decide(const std::vector<MpfiInterval>& v) const override { return decide_impl(v); }

  std::map<std::string, double> summarize(const std::vector<std::vector<Interval>>& values,
                                          const std::vector<Verdict>& verdicts,
                                          const std::vector<bool>& touches) const override {
    if (values.empty()) return {};
    const InputValues<Interval> first(values[0]);
    const auto gi = gains_.read(first);
    const auto p = lyapunov_matrix(point_gains(gi), point_value(first[period_]));
    std::map<std::string, double> out;
    out["linear_part_schur_stable"] =
        p && linear_argument_holds(gi, first[period_], *p) ? 1.0 : 0.0;
    if (out["linear_part_schur_stable"] == 0.0) return out;
    double level = kInf;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (verdicts[i] == Verdict::kCertified && !touches[i]) continue;
      const InputValues<Interval> leaf(values[i]);
      const Interval& e1 = leaf[e1_];
      const Interval& e2 = leaf[e2_];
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
  template <IntervalScalar I>
  BoxDecision decide_impl(const std::vector<I>& v) const {
    const InputValues<I> in(v);
    const auto g = gains_.read(in);
    const EsoGains pg = point_gains(g);
    const auto p = lyapunov_matrix(pg, point_value(in[period_]));
    BoxDecision d;
    if (!p || !linear_argument_holds(g, in[period_], *p)) {
      d.margins = {Interval(-kInf, kInf)};
      d.worst_margin_lo = -kInf;
      return d;  // undecided: no quadratic Lyapunov function of the linear part
    }
    const double delta = pg.delta1;
    if (in[e1_].lo() >= -delta && in[e1_].hi() <= delta) {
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
  static double point_value(double x) { return x; }
  template <IntervalScalar I>
  static double point_value(const I& x) {
    if (!x.degenerate()) {
      throw InvalidInput("eso-discrete-roa: the gains, delta1 and T must be fixed values");
    }
    return x.lo();
  }
  /// The gains as doubles (each a fixed value); δ1 must be > 0 (a linear region).
  template <class S>
  static EsoGains point_gains(const EsoGainsOf<S>& g) {
    EsoGains p;
    p.beta1 = point_value(g.beta1);
    p.beta2 = point_value(g.beta2);
    p.alpha = point_value(g.alpha);
    p.delta1 = point_value(g.delta1);
    if (!(p.delta1 > 0.0)) throw InvalidInput("eso-discrete-roa: delta1 must be > 0");
    return p;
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
  static bool linear_argument_holds(const EsoGainsOf<I>& g, const I& t,
                                    const std::array<double, 3>& pd) {
    const auto a = linear_region_map(g, t);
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

  InputList in_;
  InputSlot period_;
  EsoGainSlots gains_;
  InputSlot e1_, e2_;
};

}  // namespace

std::unique_ptr<Condition> make_eso_condition_condition(const std::vector<std::string>& axes) {
  return std::make_unique<EsoConditionCondition>(axes);
}

std::unique_ptr<Condition> make_eso_linear_discrete_condition(
    const std::vector<std::string>& axes) {
  return std::make_unique<EsoLinearDiscreteCondition>(axes);
}

std::unique_ptr<Condition> make_eso_discrete_roa_condition(const std::string& axis) {
  return std::make_unique<EsoDiscreteRoaCondition>(axis);
}

std::map<std::string, double> eso_discrete_roa_defaults() {
  return {{kEsoDiscreteRoaE1Key, 0.0}, {kEsoDiscreteRoaE2Key, 0.0}};
}

}  // namespace qc
