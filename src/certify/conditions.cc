// SPDX-License-Identifier: MIT
#include "certify/conditions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "control/eso.h"
#include "core/error.h"
#include "core/mpfi_interval.h"
#include "model/fal.h"

namespace qc {

namespace {

/// Illustrative defaults of theorem2-23 (the paper states neither M1 nor ζ0): M1 = 10 rad/s²,
/// ζ0 = 0.1 rad/s, for which (23) asks α1 >= 10/sqrt(0.1) ≈ 31.6 (σ1 = 0.5, δ2 = 0.01).
constexpr double kTheorem223DefaultM1 = 10.0;
constexpr double kTheorem223DefaultZeta0 = 0.1;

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
      out.push_back(eso_condition_margin(v[2 * i], v[2 * i + 1]));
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
    const double sigma1 = fixed_value(v[1], "attitude." + axis_ + ".sigma1");
    const double delta2 = fixed_value(v[2], "attitude." + axis_ + ".delta2");
    return {v[0] * fal(v[4], sigma1, delta2) - v[3]};
  }

 private:
  static double fixed_value(double x, const std::string&) { return x; }
  template <IntervalScalar I>
  static double fixed_value(const I& x, const std::string& key) {
    if (!x.degenerate()) {
      throw InvalidInput("theorem2-23: " + key + " must be a fixed value, not a range");
    }
    return x.lo();
  }
  std::string axis_;
};

}  // namespace

std::vector<std::string> condition_names() {
  return {"eso-linear-discrete", "eso-condition", "theorem2-23"};
}

std::unique_ptr<Condition> make_condition(const std::string& name, const ConditionSettings& s) {
  if (name == "eso-linear-discrete") {
    check_attitude_axes(s);
    return std::make_unique<EsoLinearDiscreteCondition>(s.attitude_axes);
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
  std::string known;
  for (const auto& n : condition_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("condition \"" + name + "\": unknown (known: " + known + ")");
}

std::map<std::string, double> condition_defaults(const std::string& name) {
  if (name == "theorem2-23") {
    // Not the paper's values (it gives neither): an illustrative M1 and ζ0, to be overridden.
    return {{"theorem2_23.m1", kTheorem223DefaultM1},
            {"theorem2_23.zeta0_rad_s", kTheorem223DefaultZeta0}};
  }
  return {};
}

}  // namespace qc
