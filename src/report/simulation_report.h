// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Everything `quadcert simulate` writes for one run, in one folder: trajectory.csv
/// (report/trajectory_csv.h), the figures (report/simulation_figures.h) and summary.json
/// (report/summary_json.h) with the single-run claims (sim/claims.h). Every file goes through
/// write_file_atomic / render_png, so an interrupted run never leaves a truncated file.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "quadcert/report/summary_json.h"
#include "quadcert/scenario/scenario.h"
#include "quadcert/sim/claims.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

struct RunReportOptions {
  std::filesystem::path out_dir;  ///< created if missing
  bool render_plots = true;       ///< false: no PNGs; summary.json says they were skipped
  std::string command_line;       ///< written into summary.json
  std::string run_label;          ///< added to figure titles (default: "<scenario>, <controller>")
  /// Optional: called with the stage ("writing trajectory.csv", "plotting") and the fraction
  /// of it done (a progress bar on a terminal).
  std::function<void(const std::string&, double)> progress{};
};

struct RunReport {
  std::vector<Claim> claims;                 ///< single_run_claims(result)
  std::map<std::string, std::string> plots;  ///< figure -> "rendered" or why not
  Json summary;                              ///< the content of summary.json
  std::filesystem::path out_dir;
};

/// Writes trajectory.csv, then the figures (they read it), then summary.json.
/// Throws std::runtime_error when a file cannot be written, qc::Interrupted after a signal (no
/// temporary file is left); a figure that cannot be rendered is only reported in `plots`.
RunReport write_run_report(const Scenario& scenario, const SimulationResult& result,
                           const RunReportOptions& options);

/// A short human-readable summary: scenario, divergence, key metrics, each claim's verdict,
/// where the files are.
std::string run_report_text(const Scenario& scenario, const SimulationResult& result,
                            const RunReport& report);

}  // namespace qc
