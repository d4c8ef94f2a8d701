// SPDX-License-Identifier: MIT
/// @file
/// `quadcert lyapunov-check`: parses options into qc::LyapunovCheckOptions, runs
/// qc::run_lyapunov_check (lyapunov/lyapunov_check.h), writes DIR/lyapunov.json and the plots.
/// `--replay INDEX` reruns one trajectory and writes DIR/replay-INDEX.csv.
///
/// Exit status: 0 when no claim or assumption is "violated" ("holds-approximately" counts as
/// holding: it is reserved for the full closed loop and the assumptions, where only
/// approximate validity is expected, and carries its margin), 1 when one is violated, 2 for
/// bad input (validated before anything is written).

#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/format.h"
#include "lyapunov/lyapunov_check.h"
#include "report/atomic_file.h"
#include "report/gnuplot.h"
#include "report/output_folder.h"
#include "scenario/scenario_toml.h"

namespace qc::cli {

namespace {

namespace fs = std::filesystem;

/// At most this many distinct trajectories are replayed for plots (each plot is one gnuplot
/// run; the defaults need about 20).
constexpr std::size_t kMaxPlots = 40;

/// Bounds on the sizes that multiply work and memory (bad input above them, exit status 2).
/// 10,000 idealised x trajectories take 5-7 s on 2 cores (README, Benchmarks), so 10^5 samples
/// (6·10^5 trajectories) take about 10 minutes.
constexpr long kMaxSamples = 100000;
/// One full closed-loop trajectory takes 8-10 ms: 10^4 of them about a minute on 2 cores.
constexpr long kMaxClosedLoopSamples = 10000;
/// A horizon of 1000 s is 10^6 RK4 steps of 1 ms per trajectory (the defaults: 5-20 s).
constexpr double kMaxHorizonS = 1000.0;
/// Most RK4 steps of one check in total, (6·samples·horizon + closed·horizon) / T: 10^10 steps
/// are about 10 minutes on 2 cores (3·10^7 steps/s measured by lyapunov_bench).
constexpr double kMaxTotalSteps = 1e10;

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
  int threads = 0;
};

/// A number as the replay command writes it (shortest form that reads back).
std::string num(double v) { return format_number(v); }

std::string replay_command(const LyapunovCli& c, long index) {
  std::string cmd = "quadcert lyapunov-check --scenario " + shell_quote(c.scenario);
  for (const auto& s : c.sets) cmd += " --set " + shell_quote(s);
  for (const auto& b : c.boxes) cmd += " --box " + shell_quote(b);
  cmd += " --samples " + std::to_string(c.samples) + " --closed-loop-samples " +
         std::to_string(c.closed_samples) + " --seed " + c.seed + " --sampler " + c.sampler;
  if (c.horizon_given) cmd += " --horizon " + num(c.horizon);
  if (c.zeta0 != kDefaultZeta0) cmd += " --zeta0 " + num(c.zeta0);
  if (c.accel_perturbation != 0.0) cmd += " --accel-perturbation " + num(c.accel_perturbation);
  cmd += " --out " + shell_quote(c.out) + " --replay " + std::to_string(index);
  return cmd;
}

LyapunovCheckOptions to_options(const LyapunovCli& c) {
  LyapunovCheckOptions o;
  o.samples = c.samples;
  o.closed_loop_samples = c.closed_samples;
  o.seed = parse_seed(c.seed, "--seed");
  require(c.samples <= kMaxSamples, "--samples", c.samples,
          "at most " + std::to_string(kMaxSamples) +
              " (6 idealised trajectories per sample: about 10 minutes on 2 cores, and the heat "
              "map keeps about 2.4 kB per sample)");
  require(c.closed_samples <= kMaxClosedLoopSamples, "--closed-loop-samples", c.closed_samples,
          "at most " + std::to_string(kMaxClosedLoopSamples) +
              " (one 10 s closed-loop run takes about 10 ms: 10^4 runs about a minute)");
  o.sampler = parse_sampler_kind(c.sampler);
  o.selection = parse_trajectory_selection(c.trajectory);
  if (c.horizon_given) {
    require_positive("--horizon", c.horizon);
    require(c.horizon <= kMaxHorizonS, "--horizon", c.horizon,
            "at most " + num(kMaxHorizonS) +
                " s (10^6 steps of 1 ms per trajectory; the default horizons are 5-20 s)");
    o.error_horizon_s = o.inner_horizon_s = o.closed_horizon_s = c.horizon;
    // The settle times must stay inside a short horizon.
    o.inner_settle_s = std::fmin(o.inner_settle_s, 0.5 * c.horizon);
    o.closed_settle_s = std::fmin(o.closed_settle_s, 0.5 * c.horizon);
  }
  o.zeta0 = c.zeta0;
  o.accel_perturbation = c.accel_perturbation;
  o.threads = c.threads;
  for (const auto& b : c.boxes) {
    const auto eq = b.find('=');
    const auto comma = b.find(',', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || comma == std::string::npos) {
      throw InvalidInput("--box " + b + ": must be NAME=LO,HI");
    }
    double lo = 0.0, hi = 0.0;
    try {
      lo = std::stod(b.substr(eq + 1, comma - eq - 1));
      hi = std::stod(b.substr(comma + 1));
    } catch (const std::exception&) {
      throw InvalidInput("--box " + b + ": LO and HI must be numbers");
    }
    o.boxes.set(b.substr(0, eq), lo, hi);
  }
  o.validate();
  return o;
}

/// Throws InvalidInput when the check would take more than kMaxTotalSteps RK4 steps.
void check_total_work(const LyapunovCheckOptions& o, const Scenario& sc) {
  const double h = o.error_step_s > 0.0 ? o.error_step_s : sc.sample_period_s;
  const double steps = (3.0 * double(o.samples) * (o.error_horizon_s + o.inner_horizon_s) +
                        double(o.closed_loop_samples) * o.closed_horizon_s) /
                       h;
  require(steps <= kMaxTotalSteps, "--samples x --horizon", format_significant(steps, 3) + " steps",
          "at most " + format_significant(kMaxTotalSteps, 3) +
              " RK4 steps in total ((3 samples (error horizon + inner horizon) + closed-loop "
              "samples x closed horizon) / T; about 10 minutes on 2 cores)");
}

/// Column numbers (1-based) of V and V' in the replay CSV of a claim's trajectory.
struct PlotColumns {
  int v, vdot, vdot2;
  std::string v_name, vdot_name, vdot2_name;
  int vdot_closed = 0;  ///< the closed-form V1' when it is a separate column (0: none)
};

PlotColumns plot_columns(const TrajectoryRef& ref, const ClaimEntry& c) {
  if (ref.kind == TrajectoryRef::kErrorSystem)
    return {4, 5, 7, "V1", "V1' (along)", "V1' (differenced)", 6};
  if (ref.kind == TrajectoryRef::kInnerLoop)
    return {11, 12, 13, "V3", "V3' (closed form)", "V3' (differenced)"};
  const char* pos[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (c.axis == pos[a])
      return {4 + 6 * a,           5 + 6 * a, 7 + 6 * a, "V1", "V1' (actual accel)",
              "V1' (differenced)", 6 + 6 * a};
    if (c.axis == axis_name(a))
      return {23 + 6 * a, 24 + 6 * a, 25 + 6 * a, "V3", "V3' (closed form)", "V3' (differenced)"};
  }
  return {4, 5, 7, "V1", "V1' (actual accel)", "V1' (differenced)", 6};
}

void write_plots(const Scenario& sc, const LyapunovCheckOptions& o, LyapunovCheckResult& res,
                 const fs::path& dir) {
  std::set<std::pair<long, std::string>> done;
  std::map<long, fs::path> csv_of;
  const std::set<std::string> plotted{"thm1.V1dot-negative",
                                      "thm1.V1dot-closed-form-matches-differenced",
                                      "thm2.V3dot-negative-outside-zeta0", "thm2.condition-23"};
  for (const auto& c : res.claims) {
    if (c.plot_trajectory < 0) continue;
    if (plotted.count(c.id) == 0 && c.verdict != "violated") continue;
    if (done.size() >= kMaxPlots) break;
    if (!done.insert({c.plot_trajectory, c.axis}).second) continue;
    const TrajectoryRef ref = locate_trajectory(o, c.plot_trajectory);
    if (csv_of.count(c.plot_trajectory) == 0) {
      const fs::path p =
          dir / "series" / ("trajectory-" + std::to_string(c.plot_trajectory) + ".csv");
      write_file_atomic(p, replay_trajectory_csv(sc, o, c.plot_trajectory));
      csv_of[c.plot_trajectory] = p;
    }
    const PlotColumns pc = plot_columns(ref, c);
    const std::string name =
        "trajectory-" + std::to_string(c.plot_trajectory) + "-" + c.axis + ".png";
    std::ostringstream gp;
    gp << "set terminal pngcairo size 1000,700\nset output @OUTPUT@\nset datafile separator ','\n"
       << "set multiplot layout 2,1 title "
       << gnuplot_quote(c.id + " / " + c.system + " / " + c.axis + " (trajectory " +
                        std::to_string(c.plot_trajectory) + ")")
       << "\nset grid\nset xlabel 't [s]'\n"
       << "set ylabel " << gnuplot_quote(pc.v_name) << " noenhanced\n"
       << "plot " << gnuplot_quote(fs::absolute(csv_of[c.plot_trajectory]))
       << " every 5 using 1:" << pc.v << " with lines title " << gnuplot_quote(pc.v_name) << "\n"
       << "set ylabel " << gnuplot_quote("d" + pc.v_name + "/dt") << " noenhanced\n"
       << "plot " << gnuplot_quote(fs::absolute(csv_of[c.plot_trajectory]))
       << " every 5 using 1:" << pc.vdot << " with lines title " << gnuplot_quote(pc.vdot_name)
       << ", '' every 5 using 1:" << pc.vdot2 << " with lines title "
       << gnuplot_quote(pc.vdot2_name);
    if (pc.vdot_closed > 0 && pc.vdot_closed != pc.vdot) {
      gp << ", '' every 5 using 1:" << pc.vdot_closed << " with lines dt 2 title "
         << gnuplot_quote("V1' (closed form, ideal attitude)");
    }
    gp << ", 0 with lines lc 'black' notitle\n"
       << "unset multiplot\n";
    const PlotResult pr = render_png(gp.str(), dir / name, dir);
    if (!pr.rendered)
      std::cerr << "lyapunov-check: plot " << name << " not rendered: " << pr.message << "\n";
  }
  if (!res.heat_points.empty()) {
    std::ostringstream data;
    data.precision(10);
    for (const auto& p : res.heat_points) {
      // Colour: sign(V1')·log10(1 + |V1'|) keeps the orders of magnitude visible.
      const double c =
          (p[2] > 0 ? 1.0 : (p[2] < 0 ? -1.0 : 0.0)) * std::log10(1.0 + std::abs(p[2]));
      data << p[0] << ',' << p[1] << ',' << p[2] << ',' << c << '\n';
    }
    const fs::path dat = dir / "series" / "error-system-x-V1dot-samples.csv";
    write_file_atomic(dat, data.str());
    std::ostringstream gp;
    gp << "set terminal pngcairo size 900,750\nset output @OUTPUT@\nset datafile separator ','\n"
       << "set title \"sampled V1' of the x error system (7)-(9): colour "
          "sign(V1')*log10(1+|V1'|)\"\n"
       << "set xlabel 'x-tilde1 (position error) [m]' noenhanced\nset ylabel 'x-tilde2 (velocity "
          "error) [m/s]' noenhanced\nset palette defined (-3 'blue', 0 'white', 3 'red')\n"
       << "set cbrange [-3:3]\nplot " << gnuplot_quote(fs::absolute(dat))
       << " using 1:2:4 with points pt 7 ps 0.4 palette notitle\n";
    const PlotResult pr = render_png(gp.str(), dir / "error-system-x-V1dot-map.png", dir);
    if (!pr.rendered) std::cerr << "lyapunov-check: heat map not rendered: " << pr.message << "\n";
  }
}

}  // namespace

void register_lyapunov_check(CLI::App& app, int& exit_code) {
  auto cli = std::make_shared<LyapunovCli>();
  auto* sub = app.add_subcommand(
      "lyapunov-check", "Check Theorems 1 and 2 and the ESO condition along sampled trajectories");
  sub->add_option("--scenario", cli->scenario, "scenario name or TOML file")->capture_default_str();
  sub->add_option("--set", cli->sets, "override a scenario key: KEY=VALUE (repeatable)");
  sub->add_option("--samples", cli->samples,
                  "idealised trajectories per axis and subsystem (at most " +
                      std::to_string(kMaxSamples) + ")")
      ->capture_default_str();
  sub->add_option("--closed-loop-samples", cli->closed_samples,
                  "full closed-loop runs (at most " + std::to_string(kMaxClosedLoopSamples) + ")")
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
  sub->add_option("--threads", cli->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  sub->add_flag("--no-plots", cli->no_plots, "write no PNG plots");
  sub->callback([cli, sub, &exit_code] {
    cli->horizon_given = sub->count("--horizon") > 0;
    cli->replay_given = sub->count("--replay") > 0;
    // Validate everything before anything is written.
    const LyapunovCheckOptions options = to_options(*cli);
    const Scenario scenario = load_scenario(cli->scenario, cli->sets);
    check_total_work(options, scenario);
    const fs::path dir(cli->out);
    check_output_folder(dir, "--out");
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
    for (auto& c : res.claims) {
      if (c.counterexample && c.counterexample->trajectory) {
        c.counterexample->replay = replay_command(*cli, *c.counterexample->trajectory);
      }
    }
    nlohmann::json j;
    j["scenario"] = scenario.name;
    j["controller"] = to_string(scenario.controller);
    j["options"] = {{"samples", options.samples},
                    {"closed_loop_samples", options.closed_loop_samples},
                    {"seed", options.seed},
                    {"sampler", to_string(options.sampler)},
                    {"trajectory", to_string(options.selection)},
                    {"error_horizon_s", options.error_horizon_s},
                    {"inner_horizon_s", options.inner_horizon_s},
                    {"closed_horizon_s", options.closed_horizon_s},
                    {"error_step_s",
                     options.error_step_s > 0 ? options.error_step_s : scenario.sample_period_s},
                    {"origin_radius", options.origin_radius},
                    {"closed_loop_radius", options.closed_loop_radius},
                    {"zeta0_rad_s", options.zeta0},
                    {"accel_perturbation_m_s2", options.accel_perturbation},
                    {"sets", cli->sets},
                    {"boxes", cli->boxes}};
    const nlohmann::json body = res.to_json();
    for (auto it = body.begin(); it != body.end(); ++it) j[it.key()] = *it;
    long holds = 0, approx = 0, violated = 0;
    for (const auto& c : res.claims) {
      if (c.verdict == "holds")
        ++holds;
      else if (c.verdict == "holds-approximately")
        ++approx;
      else
        ++violated;
    }
    j["summary"] = {{"holds", holds},
                    {"holds_approximately", approx},
                    {"violated", violated},
                    {"exit_status_rule",
                     "1 when any entry is violated; holds-approximately counts as holding"}};
    write_file_atomic(dir / "lyapunov.json", j.dump(2) + "\n");
    if (!cli->no_plots && gnuplot_available()) write_plots(scenario, options, res, dir);
    for (const auto& c : res.claims) {
      std::cout << c.verdict << "  " << c.id << " [" << c.system << ", " << c.axis << "]";
      if (c.verdict == "holds-approximately") std::cout << " margin " << c.margin;
      if (!c.note.empty()) std::cout << "  (" << c.note << ")";
      std::cout << "\n";
    }
    std::cout << "wrote " << (dir / "lyapunov.json").string() << " (" << res.trajectories
              << " trajectories, " << format_significant(res.wall_time_s, 3) << " s on "
              << res.threads << " threads)\n"
              << wall_time_line(res.wall_time_s) << "\n";
    exit_code = res.any_violated() ? kExitClaimViolated : kExitOk;
  });
}

}  // namespace qc::cli
