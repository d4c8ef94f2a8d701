// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The edge of `quadcert falsify`: builds a falsify/problem.h problem from words (system,
/// axis, objective, class), a scenario (gains, sample period, inertia) and `KEY=VALUE`
/// settings, and reads the same from a TOML problem file with strict keys:
///
///   system = "error-system"      # or "inner-loop"
///   axis = "x"                   # x|y|z, roll|pitch|yaw
///   objective = "peak-position-error"
///   class = "piecewise-constant"
///   method = "all"               # optional
///   budget = 300                 # optional
///   seed = 1                     # optional
///   scenario = "paper-sim"       # optional
///   [set]                        # optional: the --set keys (falsify_setting_keys())
///   bound = 2.0
///   pieces = 5
///
/// Every error is a qc::InvalidInput naming the key, the value and what is allowed.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadcert/falsify/problem.h"

namespace qc {

/// What names a problem (command line or problem file); empty / unset: not given.
struct FalsifySpec {
  std::string system, axis, objective, disturbance_class, method, scenario;
  std::optional<long> budget;
  std::optional<std::uint64_t> seed;
  std::vector<std::pair<std::string, std::string>> settings;  ///< KEY, VALUE in order
  /// Problem file: "FILE:LINE:COLUMN" of the value of each key it set (system, budget, ... and
  /// the [set] keys, bound, search.NAME, ...) that the command line did not override.
  std::map<std::string, std::string> origins;
};

/// The keys `--set` and the problem file's [set] table accept, with what each sets.
std::vector<std::pair<std::string, std::string>> falsify_setting_keys();

/// Splits "KEY=VALUE"; throws InvalidInput for text without '='.
std::pair<std::string, std::string> split_falsify_setting(const std::string& text);

/// Builds and validates the problem: the scenario (default "paper-sim") gives the axis's
/// gains, T and b = 1/I; then the settings apply in order. Throws InvalidInput (with the
/// place in the problem file of the key at fault, at_problem_origin).
FalsifyProblem build_falsify_problem(const FalsifySpec& spec);

/// The message of `e` with the place in the problem file that set the key it names: for
/// "KEY = VALUE: why" and "--set KEY=VALUE: why" (then written "set.KEY = VALUE: why") when
/// spec.origins has KEY; the message unchanged otherwise.
std::string at_problem_origin(const InvalidInput& e, const FalsifySpec& spec);

/// Reads a problem file (strict keys). Throws InvalidInput starting with FILE:LINE:COLUMN.
FalsifySpec load_falsify_problem_file(const std::string& path);

/// `base` with every field that `over` gives replaced (settings appended after base's).
FalsifySpec merge_falsify_specs(const FalsifySpec& base, const FalsifySpec& over);

}  // namespace qc
