// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The conditions of `quadcert gain-region` by name (certify/condition.h says how a box is
/// decided). Each lives in its own file and evaluates the project's templated equations, never
/// a copy of them:
///  - eso-linear-discrete, eso-discrete-roa, eso-condition: certify/eso_conditions.h;
///  - theorem2-23: certify/theorem2_23.h;
///  - position-saturation: certify/position_saturation.h;
///  - v1-decrease: certify/v1_decrease.h;
///  - performance (judged by simulation, ConditionKind::kSimulated): certify/performance.h;
///  - inner-loop-invariant (the sampled rate loop of one axis keeps its errors from a basin
///    inside a bound, by the invariant-set engine invariant/inner_loop_invariant.h):
///    certify/inner_loop_invariant_condition.h.
///
/// The attitude conditions read `attitude.<axis>.<gain>` for the axes they are built for;
/// condition-specific values (limits, bounds) are keys `<condition_with_underscores>.<name>`
/// with the defaults of condition_defaults().

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"
#include "quadcert/certify/performance.h"

namespace qc {

/// What a condition is built for.
struct ConditionSettings {
  /// Attitude axes ("roll", "pitch", "yaw") the attitude conditions check (each adds margins).
  std::vector<std::string> attitude_axes{"roll"};
  /// Position axis ("x", "y", "z") of the single-axis position conditions (v1-decrease).
  std::string position_axis = "x";
  /// Settings of the `performance` condition (judged by simulation, never certified).
  PerformanceSettings performance;
};

/// Names of every condition gain-region knows, in the order of the issue.
std::vector<std::string> condition_names();

/// Builds a condition. Throws InvalidInput for an unknown name (listing the known ones) or an
/// unknown axis.
std::unique_ptr<Condition> make_condition(const std::string& name,
                                          const ConditionSettings& settings);

/// Default values of a condition's own keys (those that are not scenario keys), e.g.
/// {"position_saturation.max_tilt_deg": 90}. Empty for conditions without own keys.
std::map<std::string, double> condition_defaults(const std::string& name);

}  // namespace qc
