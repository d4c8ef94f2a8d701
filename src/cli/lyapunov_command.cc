// SPDX-License-Identifier: MIT
// PLACEHOLDER until the report helper lands the real command.
#include "cli/commands.h"
#include <stdexcept>
namespace qc::cli {
void register_lyapunov_check(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("lyapunov-check", "Run the closed-loop simulator (not yet wired)");
  sub->callback([&exit_code] { exit_code = kExitFailure; throw std::runtime_error("lyapunov-check: not wired yet"); });
}
}  // namespace qc::cli
