// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What `quadcert reach` does before the flowpipes and around its report, shared by the program
/// (cli/reach_command.cc) and the Python module (python/module.cc), so that both compute the
/// same runs and write the same reach.json: the request, one validated run per Δ, the command
/// line reach.json records.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "quadcert/report/reach_report.h"

namespace qc {

/// What `quadcert reach` is asked (its options, already parsed).
struct ReachRequest {
  std::string system;             ///< only "arch-quad"
  std::string spec;               ///< specification file ("" for the benchmark's)
  std::vector<double> deltas;     ///< empty: kArchQuadDeltas
  double step_s = 0.01;           ///< flowpipe step [s]
  int max_pieces = 4096;          ///< most pieces of the initial box
  int simulations = 1000;         ///< random simulations besides the corners and centre
  std::uint64_t seed = 1;         ///< seed of the random simulations
  int threads = 0;                ///< 0: all cores
  std::string out = "out/reach";  ///< the output folder (recorded in the command line)
  bool no_plots = false;
};

/// The name of each request field in error messages, by library key (reach.delta,
/// flowpipe.step_s, reach.max_pieces, reach.simulations, reach.simulation_step_s): the
/// program's options ("--delta", ...) or the module's keywords.
using ReachOptionNames = std::map<std::string, std::string>;

/// One run per Δ, each validated (errors name the option by `names`, or the specification
/// file's place for a requirement). Throws InvalidInput (an unknown system too).
std::vector<ArchQuadRun> plan_reach(const ReachRequest& request, const ReachOptionNames& names);

/// The `quadcert reach ...` command line of the request, with the Δs of `runs`.
std::string reach_command_text(const ReachRequest& request, const std::vector<ArchQuadRun>& runs);

}  // namespace qc
