// SPDX-License-Identifier: MIT
/// @file
/// The quadcert program: parses arguments and dispatches to the library. Exit status:
/// 0 success (every checked claim holds), 1 a run diverged or a claim is violated, 2 bad input,
/// 3 an I/O or internal failure, 130 / 143 stopped by SIGINT / SIGTERM (core/interrupt.h).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"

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
  qc::cli::register_reach(app, exit_code);
  if (argc > 1 && argv[1][0] != '-') {
    // CLI11 would only say "A subcommand is required": name the word and the subcommands.
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == argv[1];
    }
    if (!found) {
      std::cerr << "quadcert: error: unknown subcommand '" << argv[1] << "' (subcommands: " << known
                << ")\n";
      return qc::cli::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const qc::Interrupted& e) {
    return qc::cli::report_interrupt(e);
  } catch (const CLI::ParseError& e) {
    // --help and --version (exit code 0): CLI11 prints them. Every other parse error (unknown
    // option, missing or unconvertible value, no subcommand) is bad input like any other.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "quadcert: error: " << e.what() << " (run with --help for the options)\n";
    return qc::cli::kExitBadInput;
  } catch (const qc::InvalidInput& e) {
    std::cerr << "quadcert: error: " << e.what() << "\n";
    return qc::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "quadcert: failed: " << e.what() << "\n";
    return qc::cli::kExitFailure;
  }
  return exit_code;
}
