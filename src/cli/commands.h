// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Each subcommand registers its options and its callback on the CLI11 app. The callbacks only
/// translate options into the library's options structs and call the library. They throw
/// qc::InvalidInput for bad input (main() turns it into exit status 2) and set `exit_code`.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>

#include "quadcert/core/interrupt.h"

namespace qc::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitClaimViolated = 1;  ///< also: a run diverged
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailure = 3;  ///< an internal or I/O failure

void register_simulate(CLI::App& app, int& exit_code);         // cli/simulate_command.cc
void register_lyapunov_check(CLI::App& app, int& exit_code);   // cli/lyapunov_command.cc
void register_estimator_bench(CLI::App& app, int& exit_code);  // cli/estimator_bench_command.cc
void register_falsify(CLI::App& app, int& exit_code);          // cli/falsify_command.cc
void register_gain_region(CLI::App& app, int& exit_code);      // cli/gain_region_command.cc
void register_reach(CLI::App& app, int& exit_code);            // cli/reach_command.cc

/// True when stderr is a terminal: long runs show progress only then.
bool show_progress();

/// Seconds since the program started (the whole command's wall time).
double command_wall_time_s();

/// "wall time: computation X s, whole command Y s".
std::string wall_time_line(double computation_s);

/// A seed option: decimal digits only, in [0, 2^64 - 1] (CLI11's unsigned conversion would
/// wrap "-1" to 2^64 - 1 and read "010" as octal). Throws InvalidInput naming the option.
std::uint64_t parse_seed(const std::string& text, const std::string& option);

/// Most worker threads --threads accepts: more threads than cores only add overhead, and each
/// thread reserves its own stack.
inline constexpr int kMaxThreads = 1024;

/// A --threads option: decimal digits only, in [0, kMaxThreads] (0: all cores). Throws
/// InvalidInput naming the option, the value and the range.
int parse_threads(const std::string& text, const std::string& option = "--threads");

/// Adds `--threads N` to `sub`, read as text into `text` (parse it with parse_threads).
void add_threads_option(CLI::App* sub, std::string& text);

/// Throws InvalidInput when this process was started by an MPI launcher with more than one
/// process (mpirun -n K with K > 1: OpenMPI's OMPI_COMM_WORLD_SIZE or Hydra's PMI_SIZE above
/// 1, the variables gain-region's build without MPI checks, certify/mpi_exchange.cc):
/// `command` does not share work between processes, so the K copies would each run the whole
/// job and write the same files. Called before anything is read.
void refuse_mpi_launch(const std::string& command);

/// check_output_folder (report/output_folder.h), then a probe of what the permission bits do
/// not tell (root passes access() everywhere, and /proc or a read-only mount refuse mkdir
/// whatever the bits say): creates and at once removes a folder where the run will create
/// its first one, or inside `dir` when it exists. Throws InvalidInput ("<option> = '<dir>':
/// cannot be created in '<ancestor>' (<reason>)", or "...: the folder cannot be written
/// (<reason>)" for an existing `dir`) when that fails. Leaves nothing behind.
void check_output_folder_writable(const std::string& dir, const std::string& option = "--out");

/// A progress bar on stderr, "COMMAND: STAGE [####......]  40%", called with (stage, fraction);
/// empty (no output) when stderr is not a terminal.
std::function<void(const std::string&, double)> progress_printer(const std::string& command);

/// Cleans up after an interrupt (core/interrupt.h), says on stderr what was stopped, removed
/// and kept, and returns the exit status 128 + signal.
int report_interrupt(const Interrupted& e);

}  // namespace qc::cli
