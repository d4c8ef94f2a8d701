// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Each subcommand registers its options and its callback on the CLI11 app. The callbacks only
/// translate options into the library's options structs and call the library. They throw
/// qc::InvalidInput for bad input (main() turns it into exit status 2) and set `exit_code`.

#include <CLI/CLI.hpp>

namespace qc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitClaimViolated = 1;  ///< also: a run diverged
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 3;  ///< an internal or I/O failure

void register_simulate(CLI::App& app, int& exit_code);         // cli/simulate_command.cc
void register_lyapunov_check(CLI::App& app, int& exit_code);   // cli/lyapunov_command.cc
void register_estimator_bench(CLI::App& app, int& exit_code);  // cli/estimator_bench_command.cc
void register_gain_region(CLI::App& app, int& exit_code);      // cli/gain_region_command.cc

/// True when stderr is a terminal: long runs show progress only then.
bool show_progress();

}  // namespace qc::cli
