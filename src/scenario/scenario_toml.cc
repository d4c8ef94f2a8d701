// SPDX-License-Identifier: MIT
// PROVISIONAL: built-in scenarios only, until the TOML reader lands (being written now).
#include "scenario/scenario_toml.h"

namespace qc {

std::string resolve_scenario_path(const std::string& name_or_file) { return name_or_file; }

Scenario load_scenario(const std::string& name_or_file, const std::vector<std::string>& overrides) {
  if (!overrides.empty()) throw ScenarioError("--set is not available yet");
  if (name_or_file == "paper-sim") return paper_sim_scenario();
  if (name_or_file == "paper-experiment") return paper_experiment_scenario();
  throw ScenarioError("unknown scenario " + name_or_file);
}

Scenario parse_scenario(const std::string&, const std::string& source, const std::vector<std::string>&) {
  throw ScenarioError(source + ": TOML reader not available yet");
}

std::string scenario_to_toml(const Scenario&) { return {}; }

}  // namespace qc
