// SPDX-License-Identifier: MIT
#include "certify/conditions.h"

#include <algorithm>

#include "core/error.h"

namespace qc {

namespace {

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

}  // namespace

std::vector<std::string> condition_names() { return {"eso-condition"}; }

std::unique_ptr<Condition> make_condition(const std::string& name, const ConditionSettings& s) {
  if (name == "eso-condition") {
    check_attitude_axes(s);
    return std::make_unique<EsoConditionCondition>(s.attitude_axes);
  }
  std::string known;
  for (const auto& n : condition_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("condition \"" + name + "\": unknown (known: " + known + ")");
}

std::map<std::string, double> condition_defaults(const std::string& name) {
  (void)name;
  return {};
}

}  // namespace qc
