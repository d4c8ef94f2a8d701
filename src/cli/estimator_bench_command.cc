// SPDX-License-Identifier: MIT
/// @file
/// `quadcert estimator-bench [--config FILE] [--out DIR] [--quick] [--no-plots]`: the estimator
/// benchmark of estimators/bench.h. Writes DIR/estimators.json, DIR/estimators.md and the PNGs
/// (report/estimator_bench_report.h). Exit status 0 when the paper's ESO with Table 2 gains is
/// stable at every configured sample period, 1 when it is not (a finding), 2 for bad input (nothing
/// is written), 3 an I/O or internal failure, 130 / 143 stopped by SIGINT / SIGTERM.

#include <filesystem>
#include <iostream>
#include <string>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/estimators/bench.h"
#include "quadcert/report/estimator_bench_report.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/scenario/estimator_bench_toml.h"

namespace qc::cli {

namespace {

struct EstimatorBenchArgs {
  std::string config;
  std::string out = "out/estimator-bench";
  bool quick = false;
  bool no_plots = false;
};

int run_estimator_bench_command(const EstimatorBenchArgs& a) {
  refuse_mpi_launch("estimator-bench");
  EstimatorBenchOptions options =
      a.config.empty() ? EstimatorBenchOptions{} : load_bench_config(a.config);
  if (a.quick) options = quick_options(options);
  options.validate();
  check_output_folder_writable(a.out, "--out");
  const auto bar = progress_printer("estimator-bench");
  if (bar) options.progress = [bar](double fraction) { bar("estimator jobs", fraction); };
  const EstimatorBenchResult result = run_estimator_bench(options);
  if (bar) bar("estimator jobs", 1.0);
  const OutputFolder folder(a.out);
  std::function<void(double)> plot_progress;
  if (bar) plot_progress = [bar](double fraction) { bar("plotting", fraction); };
  const BenchOutputs out = write_bench_outputs(result, a.out, !a.no_plots, plot_progress);
  for (const auto& e : out.plot_errors)
    std::cerr << "estimator-bench: plot not rendered: " << e << "\n";
  for (const auto& f : result.findings) std::cout << f << "\n";
  std::cout << "Replay of the simulator's ESO: max |z2 difference| = "
            << format_number(result.replay.max_abs_z2_difference) << "\n"
            << "Verdict: the paper's ESO with Table 2 gains is "
            << (result.paper_eso_stable_at_all_periods ? "stable" : "NOT stable")
            << " at every configured sample period.\n"
            << "Wrote " << out.files.size() << " files to " << a.out << " ("
            << result.records.size() << " records)\n"
            << wall_time_line(result.wall_time_s) << "\n";
  return result.paper_eso_stable_at_all_periods ? kExitOk : kExitClaimViolated;
}

}  // namespace

void register_estimator_bench(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EstimatorBenchArgs>();
  auto* sub = app.add_subcommand(
      "estimator-bench",
      "Benchmark the paper's nonlinear ESO and linear ESOs (convergence, peaking, noise, "
      "discrete stability at T = 1 ms and 2 ms)");
  sub->footer(
      "Exit status: 0 the paper's ESO with Table 2 gains is stable at every configured sample "
      "period; 1 it is not (a finding); 2 bad input (nothing is written); 3 an I/O or internal "
      "failure; 130 / 143 stopped by SIGINT / SIGTERM.");
  sub->add_option("--config", args->config,
                  "TOML configuration (every key: reports/estimator-bench/default-config.toml)");
  sub->add_option("--out", args->out,
                  "output folder (created; checked before the run; the files an earlier quadcert "
                  "run wrote there, listed in DIR/.quadcert-manifest, are removed first)")
      ->capture_default_str();
  sub->add_flag("--quick", args->quick, "reduced sweep for smoke tests (a few seconds)");
  sub->add_flag("--no-plots", args->no_plots, "skip the gnuplot PNGs");
  sub->callback([args, &exit_code] { exit_code = run_estimator_bench_command(*args); });
}

}  // namespace qc::cli
