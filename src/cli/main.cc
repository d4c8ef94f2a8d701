// SPDX-License-Identifier: MIT
/// @file
/// The quadcert program: parses arguments and dispatches to the library. Exit status:
/// 0 success (every checked claim holds), 1 a run diverged or a claim is violated, 2 bad input,
/// 3 an I/O or internal failure, 130 / 143 stopped by SIGINT / SIGTERM (core/interrupt.h).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  qc::install_interrupt_handlers();
  CLI::App app{"quadcert: verifies the stability claims of Yuan et al. 2019 (ADRC quadrotor)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", QUADCERT_VERSION);
  int exit_code = 0;
  qc::cli::register_simulate(app, exit_code);
  qc::cli::register_lyapunov_check(app, exit_code);
  qc::cli::register_estimator_bench(app, exit_code);
  qc::cli::register_falsify(app, exit_code);
  qc::cli::register_gain_region(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const qc::Interrupted& e) {
    return qc::cli::report_interrupt(e);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : qc::cli::kExitBadInput;
  } catch (const qc::InvalidInput& e) {
    std::cerr << "quadcert: error: " << e.what() << "\n";
    return qc::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "quadcert: failed: " << e.what() << "\n";
    return qc::cli::kExitFailure;
  }
  return exit_code;
}
