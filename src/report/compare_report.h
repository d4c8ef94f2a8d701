// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The §5.2 comparison: the same scenario (reference, initial state, plant, disturbances and
/// seed) run once with the ADRC attitude controller and once with the dual closed-loop PID
/// baseline. compare.md is a side-by-side table of every metric (ADRC, PID, ratio ADRC/PID) and
/// says how the PID gains were chosen; compare.json holds both summaries and the comparison claim
/// (sim/claims.h compare_claim).

#include <filesystem>
#include <string>

#include "report/summary_json.h"
#include "scenario/scenario.h"
#include "sim/claims.h"
#include "sim/closed_loop.h"

namespace qc {

struct CompareReport {
  Claim claim;           ///< compare.adrc-position-error-below-pid
  std::string markdown;  ///< content of compare.md
  Json json;             ///< content of compare.json
};

/// Builds the comparison. `scenario` is the shared scenario (its adrc and pid sections are the
/// gains used; its controller field is ignored); the summaries are those written for each run.
CompareReport make_compare_report(const Scenario& scenario, const SimulationResult& adrc,
                                  const SimulationResult& pid, const Json& adrc_summary,
                                  const Json& pid_summary);

/// make_compare_report, then writes out_dir/compare.md and out_dir/compare.json atomically.
CompareReport write_compare_report(const std::filesystem::path& out_dir, const Scenario& scenario,
                                   const SimulationResult& adrc, const SimulationResult& pid,
                                   const Json& adrc_summary, const Json& pid_summary);

}  // namespace qc
