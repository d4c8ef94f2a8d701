// SPDX-License-Identifier: MIT
// PLACEHOLDER until the report helper lands the real command.
#include "cli/commands.h"
#include <stdexcept>
namespace qc::cli {
void register_simulate(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("simulate", "Run the closed-loop simulator (not yet wired)");
  sub->callback([&exit_code] { exit_code = kExitFailure; throw std::runtime_error("simulate: not wired yet"); });
}
}  // namespace qc::cli
