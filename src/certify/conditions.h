// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The conditions of `quadcert gain-region` (certify/condition.h says how a box is decided).
/// Each one evaluates the project's templated equations, never a copy of them:
///  - eso-condition: β2 - ¾·β1² > 0 per attitude axis, the sufficient condition the paper
///    quotes from [30] after (19) (a condition on the gains, stated here once as the claim);
///  - (the other conditions are listed by condition_names() with what they need).
///
/// The attitude conditions read `attitude.<axis>.<gain>` for the axes they are built for;
/// condition-specific values (limits, bounds) are keys `<condition_with_underscores>.<name>`
/// with the defaults of condition_defaults().

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "certify/condition.h"

namespace qc {

/// What a condition is built for.
struct ConditionSettings {
  /// Attitude axes ("roll", "pitch", "yaw") the attitude conditions check (each adds margins).
  std::vector<std::string> attitude_axes{"roll"};
  /// Position axis ("x", "y", "z") of the single-axis position conditions (v1-decrease).
  std::string position_axis = "x";
};

/// Names of every condition gain-region knows, in the order of the issue.
std::vector<std::string> condition_names();

/// Builds a condition. Throws InvalidInput for an unknown name (listing the known ones) or an
/// unknown axis.
std::unique_ptr<Condition> make_condition(const std::string& name,
                                          const ConditionSettings& settings);

/// Default values of a condition's own keys (those that are not scenario keys), e.g.
/// {"position_saturation.max_tilt_rad": 0.5}. Empty for conditions without own keys.
std::map<std::string, double> condition_defaults(const std::string& name);

}  // namespace qc
