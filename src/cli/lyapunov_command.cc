// SPDX-License-Identifier: MIT
/// @file
/// `quadcert lyapunov-check`: parses options into qc::LyapunovCheckOptions (lyapunov/
/// lyapunov_options.h), runs qc::run_lyapunov_check (lyapunov/lyapunov_check.h) and hands the
/// result to report/lyapunov_report.h (DIR/lyapunov.json, plots, the text summary).
/// `--replay INDEX` reruns one trajectory and writes DIR/replay-INDEX.csv.
///
/// Exit status: 0 when every entry holds or holds approximately; 1 when an entry is violated,
/// and also when none is violated but some are vacuous or not-judged (they show nothing);
/// 2 for bad input (validated before anything is written).

#include <filesystem>
#include <iostream>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/falsify/worst_case_omega.h"
#include "quadcert/lyapunov/lyapunov_check.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/lyapunov_report.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/scenario/scenario_toml.h"

namespace qc::cli {

namespace {

namespace fs = std::filesystem;

struct LyapunovCli {
  std::string scenario = "paper-sim";
  std::vector<std::string> sets;
  std::vector<std::string> boxes;
  long samples = 256;
  long closed_samples = 4;
  std::string seed = "1";
  std::string out = "out/lyapunov-check";
  std::string trajectory = "all";
  std::string sampler = "halton";
  double horizon = 0.0;
  bool horizon_given = false;
  long replay = -1;
  bool replay_given = false;
  bool no_plots = false;
  double zeta0 = kDefaultZeta0;
  double accel_perturbation = 0.0;
  double ideal_attitude_tolerance = kDefaultIdealAttitudeTolerance;
  std::string threads = "0";  ///< --threads, parsed by parse_threads
  bool worst_case = false;
  bool no_invariant = false;
  std::string worst_case_method = "direct-l";
  long worst_case_budget = 200;
};

/// The program's option names in the messages of the bounds (lyapunov/lyapunov_options.h).
const LyapunovOptionNames& cli_option_names() {
  static const LyapunovOptionNames names{{"samples", "--samples"},
                                         {"closed_loop_samples", "--closed-loop-samples"},
                                         {"horizon", "--horizon"},
                                         {"total", "--samples x --horizon"}};
  return names;
}

/// The methods --worst-case-method accepts, "random | isres | ...": one search per axis and
/// objective (falsify's "all" has no meaning here: find_worst_case_omegas runs one method).
std::string worst_case_methods(const char* separator) {
  std::string s;
  for (FalsifyMethod m : all_falsify_methods())
    s += (s.empty() ? "" : separator) + std::string(to_string(m));
  return s;
}

LyapunovCheckOptions to_options(const LyapunovCli& c) {
  LyapunovCheckOptions o;
  o.samples = c.samples;
  o.closed_loop_samples = c.closed_samples;
  o.seed = parse_seed(c.seed, "--seed");
  check_lyapunov_sample_counts(c.samples, c.closed_samples, cli_option_names());
  o.sampler = parse_sampler_kind(c.sampler);
  o.selection = parse_trajectory_selection(c.trajectory);
  if (c.horizon_given) {
    check_lyapunov_horizon(c.horizon, cli_option_names());
    o.set_horizon(c.horizon);
  }
  o.zeta0 = c.zeta0;
  o.accel_perturbation = c.accel_perturbation;
  o.ideal_attitude_tolerance = c.ideal_attitude_tolerance;
  o.threads = parse_threads(c.threads);
  o.worst_case.enabled = c.worst_case;
  o.certify_invariant = !c.no_invariant;
  o.worst_case.method = c.worst_case_method;
  o.worst_case.budget = c.worst_case_budget;
  require_one_falsify_method("--worst-case-method", c.worst_case_method);  // before any work
  for (const auto& b : c.boxes) o.boxes.set_from_spec(b);
  o.validate();
  return o;
}

}  // namespace

void register_lyapunov_check(CLI::App& app, int& exit_code) {
  auto cli = std::make_shared<LyapunovCli>();
  auto* sub = app.add_subcommand(
      "lyapunov-check", "Check Theorems 1 and 2 and the ESO condition along sampled trajectories");
  sub->footer(std::string("Exit status: ") + kLyapunovExitRule +
              "; 2 bad input; 3 an I/O or internal failure; 130 / 143 stopped by SIGINT / "
              "SIGTERM.");
  sub->add_option("--scenario", cli->scenario, "scenario name or TOML file")->capture_default_str();
  sub->add_option("--set", cli->sets, "override a scenario key: KEY=VALUE (repeatable)");
  sub->add_option("--samples", cli->samples,
                  "idealised trajectories per axis and subsystem (at most " +
                      std::to_string(kLyapunovMaxSamples) + ")")
      ->capture_default_str();
  sub->add_option(
         "--closed-loop-samples", cli->closed_samples,
         "full closed-loop runs (at most " + std::to_string(kLyapunovMaxClosedLoopSamples) + ")")
      ->capture_default_str();
  sub->add_option("--seed", cli->seed,
                  "seed of the random sampler and of the disturbances, in [0, 2^64 - 1]")
      ->type_name("UINT")
      ->capture_default_str();
  sub->add_option("--out", cli->out,
                  "output folder (created; checked before the run; the files an earlier quadcert "
                  "run wrote there, listed in DIR/.quadcert-manifest, are removed first, except "
                  "with --replay, which adds replay-INDEX.csv)")
      ->capture_default_str();
  sub->add_option("--trajectory", cli->trajectory, "ideal | closed-loop | all")
      ->capture_default_str();
  sub->add_option(
      "--horizon", cli->horizon,
      "horizon of every trajectory [s] (default: error system 20, inner loop 5, closed loop 10; "
      "at most 1000)");
  sub->add_option("--sampler", cli->sampler, "halton | random")->capture_default_str();
  sub->add_option("--replay", cli->replay,
                  "rerun only trajectory INDEX and write DIR/replay-INDEX.csv");
  sub->add_option(
      "--box", cli->boxes, "sampling box NAME=LO,HI (repeatable); names: " + [] {
        std::string s;
        for (const auto& n : LyapunovBoxes::names()) s += n + " ";
        return s;
      }());
  sub->add_option("--zeta0", cli->zeta0, "the ultimate bound on |zeta| asked of (23) [rad/s]")
      ->capture_default_str();
  sub->add_option(
      "--accel-perturbation", cli->accel_perturbation,
      "constant acceleration added to the error system [m/s^2] (0: Theorem 1's system)");
  sub->add_option("--ideal-attitude-tolerance", cli->ideal_attitude_tolerance,
                  "thm1.ideal-attitude holds approximately while max |a - tau| <= this fraction "
                  "of the saturation bound (m+n)pi/2")
      ->capture_default_str();
  add_threads_option(sub, cli->threads);
  sub->add_flag("--worst-case", cli->worst_case,
                "add, per attitude axis, the omega of the ideal inner loop's own class that a "
                "search finds worst for M1 and for |zeta|/zeta0* (falsify, inner-loop, "
                "sinusoids) to the Theorem 2 entries");
  sub->add_option("--worst-case-method", cli->worst_case_method,
                  "falsify method of --worst-case (" + worst_case_methods(" | ") + ")")
      ->capture_default_str();
  sub->add_option("--worst-case-budget", cli->worst_case_budget,
                  "simulations per axis and objective of --worst-case")
      ->capture_default_str();
  sub->add_flag("--no-invariant", cli->no_invariant,
                "skip thm2.sampled-loop-bound (the certified invariant set of each axis's "
                "sampled loop, a few seconds)");
  sub->add_flag("--no-plots", cli->no_plots, "write no PNG plots");
  sub->callback([cli, sub, &exit_code] {
    refuse_mpi_launch("lyapunov-check");
    cli->horizon_given = sub->count("--horizon") > 0;
    cli->replay_given = sub->count("--replay") > 0;
    // Validate everything before anything is written.
    LyapunovCheckOptions options = to_options(*cli);
    const Scenario scenario = load_scenario(cli->scenario, cli->sets);
    check_lyapunov_total_work(options, scenario.sample_period_s, cli_option_names());
    const fs::path dir(cli->out);
    check_output_folder_writable(cli->out, "--out");
    if (options.worst_case.enabled) {
      // Deterministic (seeded): a replay repeats the searches and finds the same trajectories.
      const auto found = find_worst_case_omegas(scenario, options);
      for (std::size_t i = 0; i < found.size(); ++i) {
        const auto& r = found[i];
        std::cout << "worst case " << axis_name(int(i / 2)) << " "
                  << (i % 2 == 0 ? "m1" : "zeta-peak") << ": "
                  << (r.produced_value ? format_significant(r.best_value, 6) +
                                             (i % 2 == 0 ? " rad/s^2" : " (|zeta|/zeta0*)")
                                       : std::string("no value"))
                  << " after " << r.evaluations << " simulations (" << to_string(r.method) << "; "
                  << r.optimizer_status << (r.error.empty() ? "" : "; " + r.error) << ")\n";
      }
    }
    if (cli->replay_given) {
      const std::string csv = replay_trajectory_csv(scenario, options, cli->replay);
      const OutputFolder folder(dir, OutputFolder::Mode::kAdd);  // beside the check it replays
      const fs::path p = dir / ("replay-" + std::to_string(cli->replay) + ".csv");
      write_file_atomic(p, csv);
      std::cout << "replayed trajectory " << cli->replay << ": " << p.string() << "\n";
      exit_code = kExitOk;
      return;
    }
    LyapunovCheckOptions run_options = options;
    const auto bar = progress_printer("lyapunov-check");
    if (bar) {
      run_options.progress = [bar](long done, long count) {
        bar("trajectories", double(done) / double(count));
      };
    }
    LyapunovCheckResult res = run_lyapunov_check(scenario, run_options);
    const OutputFolder folder(dir);
    const LyapunovInvocation inv{cli->scenario, cli->sets, cli->out};
    attach_replay_commands(res, inv, options);
    write_file_atomic(dir / "lyapunov.json",
                      lyapunov_json(scenario, options, inv, res).dump(2) + "\n");
    if (!cli->no_plots && gnuplot_available()) {
      for (const auto& m : write_lyapunov_plots(scenario, options, res, dir))
        std::cerr << "lyapunov-check: " << m << "\n";
    }
    std::cout << lyapunov_text(res);
    std::cout << "wrote " << (dir / "lyapunov.json").string() << " (" << res.trajectories
              << " trajectories, " << format_significant(res.wall_time_s, 3) << " s on "
              << res.threads << " threads)\n"
              << wall_time_line(res.wall_time_s) << "\n";
    exit_code = res.counts().all_shown() ? kExitOk : kExitClaimViolated;
  });
}

}  // namespace qc::cli
