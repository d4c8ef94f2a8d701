// SPDX-License-Identifier: MIT
#include "quadcert/certify/theorem2_23.h"

#include <vector>

#include "quadcert/certify/condition_inputs.h"
#include "quadcert/control/nlsef.h"
#include "quadcert/loops/inner_loop_lyapunov.h"

namespace qc {

namespace {

/// The illustrative defaults of the header comment.
struct Theorem223Defaults {
  double m1_rad_s2 = 10.0;
  double zeta0_rad_s = 0.1;
};

/// Condition (23) with M1 and ζ0 given. σ1 and δ2 are fixed values (the interval fal of
/// core/interval.h takes them as doubles).
class Theorem223Condition : public TemplatedCondition<Theorem223Condition> {
 public:
  explicit Theorem223Condition(const std::string& axis)
      : alpha1_(in_.scenario_key(attitude_key(axis, "alpha1"), "(rad/s)^(1-sigma1)/s")),
        sigma1_(in_.scenario_key(attitude_key(axis, "sigma1"), "-")),
        delta2_(in_.scenario_key(attitude_key(axis, "delta2"), "rad/s")),
        m1_(in_.condition_key(kTheorem223M1Key, "rad/s^2")),
        zeta0_(in_.condition_key(kTheorem223Zeta0Key, "rad/s")) {}
  std::string name() const override { return "theorem2-23"; }
  std::string claim() const override {
    return "condition (23) of Theorem 2: alpha1 fal(zeta0, sigma1, delta2) >= M1, with M1 (the "
           "bound on |v' + beta1 e1|) and zeta0 GIVEN as theorem2_23.m1 and "
           "theorem2_23.zeta0_rad_s; a certificate relative to a given M1 is not a certificate "
           "of the loop (M1 is not derived here)";
  }
  std::vector<ConditionInput> inputs() const override { return in_.inputs(); }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"alpha1_fal_zeta0_minus_m1", "alpha1 fal(zeta0, sigma1, delta2) - M1", false}};
  }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    const InputValues<S> in(v);
    return {condition23_margin(nlsef_gains(in), in[m1_], in[zeta0_])};
  }

 private:
  /// The NLSEF gains of the axis: α1 from the box, σ1 and δ2 fixed values.
  template <class S>
  NlsefGainsOf<S> nlsef_gains(const InputValues<S>& in) const {
    const auto& keys = in_.inputs();
    const double sigma1 = fixed_input_value(in[sigma1_], name(), keys[sigma1_.index].key);
    const double delta2 = fixed_input_value(in[delta2_], name(), keys[delta2_.index].key);
    return NlsefGainsOf<S>{in[alpha1_], S(sigma1), S(delta2)};
  }

  InputList in_;
  InputSlot alpha1_, sigma1_, delta2_, m1_, zeta0_;
};

}  // namespace

std::unique_ptr<Condition> make_theorem2_23_condition(const std::string& axis) {
  return std::make_unique<Theorem223Condition>(axis);
}

std::map<std::string, double> theorem2_23_defaults() {
  const Theorem223Defaults d;
  return {{kTheorem223M1Key, d.m1_rad_s2}, {kTheorem223Zeta0Key, d.zeta0_rad_s}};
}

}  // namespace qc
