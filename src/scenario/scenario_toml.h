// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Scenario files: TOML that maps key by key onto qc::Scenario (scenario/scenario.h).
/// Every field of Scenario is a key (reference: scenarios/README.md); an unknown key is an
/// error; a malformed file is rejected with its file, line, column and key; a value out of
/// range is rejected with the key, the value and the allowed range. `--set key=value`
/// overrides one key (dotted path).
///
/// Every key is optional: a missing key keeps the value of the base scenario, which is
/// paper_sim_scenario() unless the file sets `[scenario] base = "paper-experiment"`
/// (paper_experiment_scenario()). `base` can be set only in a file.

#include <map>
#include <string>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/scenario/scenario.h"

namespace qc {

/// A scenario that could not be read. what() = "<file>:<line>:<column>: <key>: <problem>".
class ScenarioError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// Finds a scenario by name (scenarios/NAME.toml in the source tree's scenarios folder, then
/// ./scenarios/NAME.toml) or by file path (anything containing '/' or ending in .toml).
/// Throws ScenarioError when the file does not exist (for a name: listing the scenarios
/// available in those folders).
std::string resolve_scenario_path(const std::string& name_or_file);

/// Reads a scenario file, applies the `key=value` overrides in order, validates.
///
/// An override's key is dotted ("attitude.roll.alpha1", "initial.position_m", or one array
/// element "initial.position_m[1]"); its value is read as a TOML value ("20", "1e-3", "[1,2,3]",
/// "\"pid\""); for a string key, text that is not a TOML string is taken as it is ("pid").
///
/// Throws ScenarioError for a bad file, an unknown key, a wrong type, a bad override and a
/// value out of range (Scenario::validate()'s message, prefixed with "<file>:<line>:<column>"
/// of the value that set the key, or "--set key=value" for an override).
Scenario load_scenario(const std::string& name_or_file,
                       const std::vector<std::string>& overrides = {});

/// Parses scenario TOML text; `source` names it in error messages.
Scenario parse_scenario(const std::string& toml_text, const std::string& source,
                        const std::vector<std::string>& overrides = {});

/// Writes every key of `scenario` as TOML, doubles in the shortest form that reads back as the
/// same double: parse_scenario(scenario_to_toml(s)) == s exactly (round trip). Throws
/// InvalidInput for a seed above 2^63 - 1 (TOML integers are signed 64-bit).
std::string scenario_to_toml(const Scenario& scenario);

/// Every number key of the schema ("attitude.roll.beta1", "scenario.sample_period_s", ...) with
/// its value in `scenario`, for analyses that name parameters by their scenario key
/// (gain-region).
std::map<std::string, double> scenario_numbers(const Scenario& scenario);

/// Sets the number key `key` of `scenario` to `value` (not validated here: call
/// Scenario::validate()). Throws ScenarioError for a key that is not a number key.
void set_scenario_number(Scenario& scenario, const std::string& key, double value);

}  // namespace qc
