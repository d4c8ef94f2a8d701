// SPDX-License-Identifier: MIT
/// @file
/// `quadcert simulate`: loads and validates a scenario, runs the closed-loop simulator
/// (sim/closed_loop.h) and writes its report (report/simulation_report.h); with --compare runs
/// ADRC and the PID baseline and writes the §5.2 comparison (report/compare_report.h).
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/report/compare_report.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/report/simulation_report.h"
#include "quadcert/scenario/disturbance_csv.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/closed_loop.h"

namespace qc::cli {

namespace {

struct SimulateArgs {
  std::string scenario = "paper-sim";
  std::vector<std::string> overrides;
  std::string out_dir = "out/simulate";
  std::optional<double> duration_s;
  std::string disturbance_file;  ///< --disturbance-file (empty: none)
  bool compare = false;
  bool no_plots = false;
};

/// The command line that reproduces this run (options in canonical order).
std::string command_line(const SimulateArgs& a) {
  std::string cmd = "quadcert simulate --scenario " + shell_quote(a.scenario);
  for (const auto& o : a.overrides) cmd += " --set " + shell_quote(o);
  if (a.duration_s) cmd += " --duration " + shell_quote(format_number(*a.duration_s));
  if (!a.disturbance_file.empty()) cmd += " --disturbance-file " + shell_quote(a.disturbance_file);
  cmd += " --out " + shell_quote(a.out_dir);
  if (a.compare) cmd += " --compare";
  if (a.no_plots) cmd += " --no-plots";
  return cmd;
}

/// Runs one scenario (the computation), timed.
SimulationResult run_one(const Scenario& s, const DisturbanceSeries* added, double& computation_s) {
  SimulationOptions opt;
  opt.added_disturbance = added;
  if (const auto bar = progress_printer("simulate")) {
    const std::string stage = "simulating " + s.name + " (" + to_string(s.controller) + ")";
    opt.progress = [bar, stage](double fraction) { bar(stage, fraction); };
  }
  SimulationResult result = simulate(s, opt);
  if (opt.progress) opt.progress(1.0);
  computation_s += result.wall_time_s;
  return result;
}

/// Writes one run's report into `dir` and prints its summary.
RunReport write_one(const Scenario& s, const SimulationResult& result,
                    const std::filesystem::path& dir, const SimulateArgs& args) {
  RunReportOptions ro;
  ro.out_dir = dir;
  ro.render_plots = !args.no_plots;
  ro.command_line = command_line(args);
  ro.progress = progress_printer("simulate");
  RunReport report = write_run_report(s, result, ro);
  std::cout << run_report_text(s, result, report);
  return report;
}

void run_simulate(const SimulateArgs& args, int& exit_code) {
  refuse_mpi_launch("simulate");
  // Everything is loaded and validated before anything is computed or written.
  Scenario scenario = load_scenario(args.scenario, args.overrides);
  if (args.duration_s) {
    require_positive("--duration", *args.duration_s);
    scenario.duration_s = *args.duration_s;
    try {
      scenario.validate();
    } catch (const InvalidInput& e) {
      throw InvalidInput("--duration " + format_number(*args.duration_s) + ": " + e.what());
    }
  }
  // The PID baseline follows the vehicle's inertia per axis (an axis the scenario tuned itself
  // keeps its gains).
  if (args.compare || scenario.controller == AttitudeControllerKind::kPid) {
    scenario.pid = pid_baseline_for(scenario);
  }
  scenario.validate();
  std::optional<DisturbanceSeries> added;
  if (!args.disturbance_file.empty()) {
    added = load_disturbance_series_csv(args.disturbance_file, scenario.sample_period_s);
  }
  const DisturbanceSeries* added_ptr = added ? &*added : nullptr;
  const std::filesystem::path out(args.out_dir);
  check_output_folder_writable(args.out_dir, "--out");
  double computation_s = 0.0;
  if (!args.compare) {
    const SimulationResult result = run_one(scenario, added_ptr, computation_s);
    const OutputFolder folder(out);
    write_one(scenario, result, out, args);
    std::cout << wall_time_line(computation_s) << "\n";
    exit_code = result.diverged ? kExitClaimViolated : kExitOk;
    return;
  }
  Scenario adrc = scenario;
  adrc.controller = AttitudeControllerKind::kAdrc;
  Scenario pid = scenario;
  pid.controller = AttitudeControllerKind::kPid;
  adrc.validate();
  pid.validate();
  const SimulationResult a = run_one(adrc, added_ptr, computation_s);
  const OutputFolder folder(out);
  const RunReport ra = write_one(adrc, a, out / "adrc", args);
  const SimulationResult p = run_one(pid, added_ptr, computation_s);
  const RunReport rp = write_one(pid, p, out / "pid", args);
  const CompareReport cmp = write_compare_report(out, scenario, a, p, ra.summary, rp.summary);
  std::cout << "claim " << cmp.claim.id << ": " << to_string(cmp.claim.verdict) << " ("
            << cmp.claim.detail << ")\n"
            << "comparison in " << (out / "compare.md").string() << " and "
            << (out / "compare.json").string() << "\n"
            << wall_time_line(computation_s) << "\n";
  exit_code = (a.diverged || p.diverged) ? kExitClaimViolated : kExitOk;
}

}  // namespace

void register_simulate(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand(
      "simulate",
      "Run the closed-loop simulator on a scenario and write trajectory.csv, summary.json and "
      "the paper's Figures 2-6 (PNG) into the output folder.\n"
      "Exit status: 0 the run did not diverge, 1 it diverged (with --compare: either run), 2 "
      "bad input (nothing is written), 3 an I/O or internal failure, 130 / 143 stopped by "
      "SIGINT / SIGTERM (temporary files removed; stderr lists the files kept). The paper's "
      "claims are "
      "REPORTED in summary.json (verdict holds / violated / not-judged) but a violated claim "
      "does not change the exit status: simulate reports claims, lyapunov-check judges them.");
  sub->add_option("--scenario", args->scenario, "Scenario name (scenarios/NAME.toml) or TOML file")
      ->capture_default_str();
  sub->add_option("--set", args->overrides,
                  "Override one scenario key, KEY=VALUE (dotted key; repeatable, applied in order)")
      ->allow_extra_args(false);
  sub->add_option("--out", args->out_dir,
                  "Output folder (created; checked before the run). The files an earlier quadcert "
                  "run wrote there (listed in DIR/.quadcert-manifest) are removed first; other "
                  "files are kept")
      ->capture_default_str();
  sub->add_option("--duration", args->duration_s,
                  "Simulated time [s], at least one sample period T: shorthand for --set "
                  "scenario.duration_s=S, applied after every --set; rounded to the nearest whole "
                  "number of samples (stdout and summary.json duration_s_rounded say so)");
  sub->add_option("--disturbance-file", args->disturbance_file,
                  "CSV of an added force/torque series (the disturbance.csv that quadcert falsify "
                  "--system closed-loop writes: t_s,force_x_N,force_y_N,force_z_N,torque_roll_Nm,"
                  "torque_pitch_Nm,torque_yaw_Nm, row k at t = k*T), held over each sample on top "
                  "of the scenario's disturbances; zero after its last row");
  sub->add_flag("--compare", args->compare,
                "Run ADRC and the PID baseline on the same scenario and disturbances: DIR/adrc, "
                "DIR/pid, DIR/compare.md, DIR/compare.json");
  sub->add_flag("--no-plots", args->no_plots, "Do not render the PNG figures");
  sub->callback([args, &exit_code] { run_simulate(*args, exit_code); });
}

}  // namespace qc::cli
