// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Scenario files: TOML that maps key by key onto qc::Scenario (scenario/scenario.h).
/// Every field of Scenario is a key; an unknown key is an error; a malformed file is rejected
/// with its file, line, column and key; a value out of range is rejected with the key, the
/// value and the allowed range. `--set key=value` overrides one key (dotted path).

#include <string>
#include <vector>

#include "core/error.h"
#include "scenario/scenario.h"

namespace qc {

/// A scenario that could not be read. what() = "<file>:<line>:<column>: <key>: <problem>".
class ScenarioError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// Finds a scenario by name (scenarios/NAME.toml in the source tree's scenarios folder, then
/// ./scenarios/NAME.toml) or by file path (anything containing '/' or ending in .toml).
std::string resolve_scenario_path(const std::string& name_or_file);

/// Reads a scenario file, applies the `key=value` overrides in order, validates.
/// Throws ScenarioError (bad file, unknown key, bad override) or InvalidInput (out of range).
Scenario load_scenario(const std::string& name_or_file,
                       const std::vector<std::string>& overrides = {});

/// Parses scenario TOML text; `source` names it in error messages.
Scenario parse_scenario(const std::string& toml_text, const std::string& source,
                        const std::vector<std::string>& overrides = {});

/// Writes every key of `scenario` as TOML; parse_scenario(to_toml(s)) == s (round trip).
std::string scenario_to_toml(const Scenario& scenario);

}  // namespace qc
