// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// summary.json of one run: the scenario, whether it diverged (when and why), the metrics of
/// sim/closed_loop.h SimulationMetrics, the claims of sim/claims.h, the plots, the version, the
/// command line and the full effective scenario as TOML (so that the run can be replayed).
/// A metric that is not defined (NaN, or infinite) is written as null.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/report/verdict_json.h"
#include "quadcert/scenario/scenario.h"
#include "quadcert/sim/claims.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// What the summary needs beyond the scenario and the result.
struct SummaryContext {
  std::string command_line;  ///< the command that made the run (written as given)
  /// Plot name -> "rendered" or the reason it was not; absent: no "plots" key.
  std::optional<std::map<std::string, std::string>> plots;
};

/// {id, statement, verdict, holds (null when not judged), value, threshold, unit, detail}, and
/// the judgement's other keys (report/verdict_json.h: shown, threshold_name, margin, reason).
Json claim_to_json(const Claim& claim);

/// The whole summary object (see the file comment; keys documented in the README).
Json summary_json(const Scenario& scenario, const SimulationResult& result,
                  const std::vector<Claim>& claims, const SummaryContext& context);

/// The summary as written to summary.json: indented by 2, with a final newline.
std::string summary_json_text(const Json& summary);

}  // namespace qc
