// SPDX-License-Identifier: MIT
/// @file
/// `quadcert reach --system arch-quad [--spec FILE] [--delta D]... [--step S] [--max-pieces N]
/// [--simulations N] [--seed S] [--threads N] [--out DIR] [--no-plots]`: validated reachable
/// sets (reach/arch_quad.h) of the ARCH-COMP NLN quadrotor benchmark for each Δ (default the
/// benchmark's 0.1, 0.4 and 0.8) against the benchmark's specification or a --spec file
/// (scenario/reach_spec_toml.h). Writes DIR/reach.json, DIR/flowpipe-delta-D.csv and a PNG per
/// bounded state (report/reach_report.h). Exit status 0 when every requirement of
/// every Δ is certified, 1 when one is falsified or undecided, 2 for bad input (nothing is
/// written), 3 an I/O or internal failure, 130 / 143 stopped by SIGINT / SIGTERM.

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/reach/arch_quad.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/report/reach_report.h"
#include "quadcert/report/reach_run.h"
#include "quadcert/scenario/reach_spec_toml.h"

namespace qc::cli {

namespace {

struct ReachArgs {
  std::string system;
  std::string spec;
  std::vector<double> deltas;
  double step_s = 0.01;
  int max_pieces = 4096;
  int simulations = 1000;
  std::string seed = "1";
  std::string threads = "0";
  std::string out = "out/reach";
  bool no_plots = false;
};

int run_reach_command(const ReachArgs& a) {
  refuse_mpi_launch("reach");
  ReachRequest request;
  request.system = a.system;
  request.spec = a.spec;
  request.deltas = a.deltas;
  request.step_s = a.step_s;
  request.max_pieces = a.max_pieces;
  request.simulations = a.simulations;
  request.seed = parse_seed(a.seed, "--seed");
  request.threads = parse_threads(a.threads);
  request.out = a.out;
  request.no_plots = a.no_plots;
  std::vector<ArchQuadRun> runs = plan_reach(request, {{"system", "--system"},
                                                       {"reach.delta", "--delta"},
                                                       {"flowpipe.step_s", "--step"},
                                                       {"reach.max_pieces", "--max-pieces"},
                                                       {"reach.simulations", "--simulations"},
                                                       {"reach.simulation_step_s", "--step"}});
  check_output_folder_writable(a.out, "--out");
  const auto bar = progress_printer("reach");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (bar)
      bar("Delta = " + format_number(runs[i].options.delta), double(i) / double(runs.size()));
    runs[i].result = reach_arch_quad(runs[i].options);
    throw_if_interrupted();
  }
  if (bar) bar("done", 1.0);
  const OutputFolder folder(a.out);
  const ReachOutputs out =
      write_reach_outputs(runs, reach_command_text(request, runs), a.out, !a.no_plots);
  for (const auto& e : out.plot_errors) std::cerr << "reach: plot not rendered: " << e << "\n";
  bool all = true;
  double total_s = 0.0;
  for (const auto& run : runs) {
    const ArchQuadReachResult& r = run.result;
    all = all && r.verdict == Verdict::kCertified;
    total_s += r.wall_time_s;
    std::cout << "Delta = " << format_number(run.options.delta) << ": " << to_string(r.verdict)
              << " (" << r.pieces.size() << " piece(s), " << format_significant(r.wall_time_s, 3)
              << " s)\n";
    for (std::size_t k = 0; k < r.requirements.size(); ++k) {
      const auto& q = r.requirements[k];
      const std::size_t output = run.options.requirements[k].output;
      const std::string unit = std::string(" ") + kArchQuadStateUnits[output];
      std::cout << "  " << q.text << ": " << to_string(q.verdict);
      if (q.verdict == Verdict::kFalsified) {
        std::cout << " by " << format_significant(-q.margin, 4) << unit
                  << " at t = " << format_significant(q.witness_time_s, 4) << " s"
                  << (q.witness_validated ? " (validated by the flowpipe from the witness)"
                                          : " (simulated; not validated)");
      } else {
        std::cout << ", enclosure slack " << format_significant(q.margin, 4) << unit
                  << ", simulated slack " << format_significant(q.simulated_margin, 4) << unit;
      }
      std::cout << "\n";
    }
    if (!r.undecided_because.empty()) std::cout << "  undecided: " << r.undecided_because << "\n";
    std::vector<std::size_t> shown;
    for (const auto& q : run.options.requirements) {
      if (std::find(shown.begin(), shown.end(), q.output) == shown.end()) shown.push_back(q.output);
    }
    for (std::size_t i : shown) {
      std::cout << "  " << kArchQuadStateNames[i] << " (" << kArchQuadStateAliases[i]
                << ") at the horizon: enclosure [" << format_significant(r.final_states[i].lo(), 7)
                << ", " << format_significant(r.final_states[i].hi(), 7) << "] "
                << kArchQuadStateUnits[i] << ", simulations ["
                << format_significant(r.sim_final_lo[i], 7) << ", "
                << format_significant(r.sim_final_hi[i], 7) << "] " << kArchQuadStateUnits[i]
                << "\n";
    }
  }
  std::cout << "Wrote " << out.files.size() << " files to " << a.out << "\n"
            << wall_time_line(total_s) << "\n";
  return all ? kExitOk : kExitClaimViolated;
}

}  // namespace

void register_reach(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ReachArgs>();
  auto* sub = app.add_subcommand(
      "reach",
      "Validated reachable sets (interval Taylor flowpipes on zonotopes) and a verdict per "
      "requirement: the ARCH-COMP NLN quadrotor benchmark");
  sub->footer(
      "Exit status: 0 every requirement of every Delta certified; 1 one falsified or undecided; "
      "2 bad input (nothing is written); 3 an I/O or internal failure; 130 / 143 stopped by "
      "SIGINT / SIGTERM.");
  sub->add_option("--system", args->system, "the system: arch-quad (the ARCH-COMP QUAD benchmark)")
      ->required();
  sub->add_option("--spec", args->spec,
                  "specification file ([[requirement]] tables: output, above/below, from_s/to_s "
                  "or at_s; default the benchmark's three requirements on the height)");
  sub->add_option("--delta", args->deltas,
                  "initial box half-width Delta of x1..x6, repeatable (default: 0.1, 0.4, 0.8)");
  sub->add_option("--step", args->step_s, "flowpipe step [s], in [0.001, 0.1]")
      ->capture_default_str();
  sub->add_option("--max-pieces", args->max_pieces,
                  "most pieces the initial box is split into, in [1, 65536]")
      ->capture_default_str();
  sub->add_option("--simulations", args->simulations,
                  "random simulations from the box besides its 64 corners and centre")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "seed of the random simulations")->capture_default_str();
  add_threads_option(sub, args->threads);
  sub->add_option("--out", args->out,
                  "output folder (created; checked before the run; the files an earlier quadcert "
                  "run wrote there, listed in DIR/.quadcert-manifest, are removed first)")
      ->capture_default_str();
  sub->add_flag("--no-plots", args->no_plots, "skip the gnuplot PNGs");
  sub->callback([args, &exit_code] { exit_code = run_reach_command(*args); });
}

}  // namespace qc::cli
