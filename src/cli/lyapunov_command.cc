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

#include "cli/commands.h"
#include "core/error.h"
#include "lyapunov/lyapunov_check.h"
#include "report/atomic_file.h"
#include "report/gnuplot.h"
#include "report/lyapunov_report.h"
#include "scenario/scenario_toml.h"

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
  int threads = 0;
};

LyapunovCheckOptions to_options(const LyapunovCli& c) {
  LyapunovCheckOptions o;
  o.samples = c.samples;
  o.closed_loop_samples = c.closed_samples;
  try {
    std::size_t pos = 0;
    o.seed = std::stoull(c.seed, &pos);
    if (pos != c.seed.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InvalidInput("--seed = " + c.seed + ": must be a non-negative integer");
  }
  o.sampler = parse_sampler_kind(c.sampler);
  o.selection = parse_trajectory_selection(c.trajectory);
  if (c.horizon_given) o.set_horizon(c.horizon);
  o.zeta0 = c.zeta0;
  o.accel_perturbation = c.accel_perturbation;
  o.ideal_attitude_tolerance = c.ideal_attitude_tolerance;
  o.threads = c.threads;
  for (const auto& b : c.boxes) o.boxes.set_from_spec(b);
  o.validate();
  return o;
}

}  // namespace

void register_lyapunov_check(CLI::App& app, int& exit_code) {
  auto cli = std::make_shared<LyapunovCli>();
  auto* sub = app.add_subcommand(
      "lyapunov-check", "Check Theorems 1 and 2 and the ESO condition along sampled trajectories");
  sub->footer(std::string("Exit status: ") + kLyapunovExitRule + "; 2 bad input.");
  sub->add_option("--scenario", cli->scenario, "scenario name or TOML file")->capture_default_str();
  sub->add_option("--set", cli->sets, "override a scenario key: KEY=VALUE (repeatable)");
  sub->add_option("--samples", cli->samples, "idealised trajectories per axis and subsystem")
      ->capture_default_str();
  sub->add_option("--closed-loop-samples", cli->closed_samples, "full closed-loop runs")
      ->capture_default_str();
  sub->add_option("--seed", cli->seed, "seed of the random sampler and of the disturbances")
      ->capture_default_str();
  sub->add_option("--out", cli->out, "output folder")->capture_default_str();
  sub->add_option("--trajectory", cli->trajectory, "ideal | closed-loop | all")
      ->capture_default_str();
  sub->add_option(
      "--horizon", cli->horizon,
      "horizon of every trajectory [s] (default: error system 20, inner loop 5, closed loop 10)");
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
  sub->add_option("--threads", cli->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  sub->add_flag("--no-plots", cli->no_plots, "write no PNG plots");
  sub->callback([cli, sub, &exit_code] {
    cli->horizon_given = sub->count("--horizon") > 0;
    cli->replay_given = sub->count("--replay") > 0;
    // Validate everything before anything is written.
    const LyapunovCheckOptions options = to_options(*cli);
    const Scenario scenario = load_scenario(cli->scenario, cli->sets);
    const fs::path dir(cli->out);
    if (cli->replay_given) {
      const std::string csv = replay_trajectory_csv(scenario, options, cli->replay);
      const fs::path p = dir / ("replay-" + std::to_string(cli->replay) + ".csv");
      write_file_atomic(p, csv);
      std::cout << "replayed trajectory " << cli->replay << ": " << p.string() << "\n";
      exit_code = kExitOk;
      return;
    }
    LyapunovCheckResult res = run_lyapunov_check(scenario, options);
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
              << " trajectories, " << res.wall_time_s << " s on " << res.threads << " threads)\n";
    exit_code = res.counts().all_shown() ? kExitOk : kExitClaimViolated;
  });
}

}  // namespace qc::cli
