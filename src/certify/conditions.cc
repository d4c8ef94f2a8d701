// SPDX-License-Identifier: MIT
#include "quadcert/certify/conditions.h"

#include <algorithm>

#include "quadcert/certify/eso_conditions.h"
#include "quadcert/certify/inner_loop_invariant_condition.h"
#include "quadcert/certify/position_saturation.h"
#include "quadcert/certify/theorem2_23.h"
#include "quadcert/certify/v1_decrease.h"
#include "quadcert/core/error.h"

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

/// The one attitude axis of a single-axis condition.
const std::string& single_attitude_axis(const std::string& name, const ConditionSettings& s) {
  check_attitude_axes(s);
  if (s.attitude_axes.size() != 1) {
    throw InvalidInput(name + ": give exactly one attitude axis (attitude_axes)");
  }
  return s.attitude_axes[0];
}

}  // namespace

std::vector<std::string> condition_names() {
  return {"eso-linear-discrete", "eso-discrete-roa", "eso-condition", "theorem2-23",
          "position-saturation", "v1-decrease",      "performance",   "inner-loop-invariant"};
}

std::unique_ptr<Condition> make_condition(const std::string& name, const ConditionSettings& s) {
  if (name == "eso-linear-discrete") {
    check_attitude_axes(s);
    return make_eso_linear_discrete_condition(s.attitude_axes);
  }
  if (name == "eso-discrete-roa") {
    return make_eso_discrete_roa_condition(single_attitude_axis(name, s));
  }
  if (name == "theorem2-23") return make_theorem2_23_condition(single_attitude_axis(name, s));
  if (name == "eso-condition") {
    check_attitude_axes(s);
    return make_eso_condition_condition(s.attitude_axes);
  }
  if (name == "position-saturation") return make_position_saturation_condition();
  if (name == "v1-decrease") return make_v1_decrease_condition(s.position_axis);
  if (name == "performance") return make_performance_condition(s.performance);
  if (name == "inner-loop-invariant") {
    return make_inner_loop_invariant_condition(single_attitude_axis(name, s));
  }
  std::string known;
  for (const auto& n : condition_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("condition \"" + name + "\": unknown (known: " + known + ")");
}

std::map<std::string, double> condition_defaults(const std::string& name) {
  if (name == "eso-discrete-roa") return eso_discrete_roa_defaults();
  if (name == "position-saturation") return position_saturation_defaults();
  if (name == "theorem2-23") return theorem2_23_defaults();
  if (name == "v1-decrease") return v1_decrease_defaults();
  if (name == "inner-loop-invariant") return inner_loop_invariant_defaults();
  return {};
}

}  // namespace qc
