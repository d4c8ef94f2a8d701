// SPDX-License-Identifier: MIT
/// @file
/// `quadcert simulate`: loads and validates a scenario, runs the closed-loop simulator
/// (sim/closed_loop.h) and writes its report (report/simulation_report.h); with --compare runs
/// ADRC and the PID baseline and writes the §5.2 comparison (report/compare_report.h).
#include <charconv>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "report/compare_report.h"
#include "report/simulation_report.h"
#include "scenario/scenario_toml.h"
#include "sim/closed_loop.h"

namespace qc::cli {

namespace {

/// Width of the progress bar on stderr [characters].
constexpr int kProgressBarWidth = 40;

struct SimulateArgs {
  std::string scenario = "paper-sim";
  std::vector<std::string> overrides;
  std::string out_dir = "out/simulate";
  std::optional<double> duration_s;
  bool compare = false;
  bool no_plots = false;
};

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789-_./=,:+") == std::string::npos;
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The command line that reproduces this run (options in canonical order).
std::string command_line(const SimulateArgs& a) {
  std::string cmd = "quadcert simulate --scenario " + shell_quote(a.scenario);
  for (const auto& o : a.overrides) cmd += " --set " + shell_quote(o);
  if (a.duration_s) {
    // Shortest text that reads back as the same double.
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, *a.duration_s);
    cmd += " --duration " + shell_quote(std::string(buf, res.ptr));
  }
  cmd += " --out " + shell_quote(a.out_dir);
  if (a.compare) cmd += " --compare";
  if (a.no_plots) cmd += " --no-plots";
  return cmd;
}

std::function<void(double)> progress_bar(const std::string& label) {
  if (!show_progress()) return {};
  return [label](double fraction) {
    const int filled = static_cast<int>(fraction * kProgressBarWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kProgressBarWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %3d%%", label.c_str(), bar.c_str(),
                 static_cast<int>(fraction * 100.0));
    std::fflush(stderr);
  };
}

/// Runs one scenario, writes its report into `dir`, prints its summary; returns the result.
struct Run {
  SimulationResult result;
  RunReport report;
};

Run run_one(const Scenario& s, const std::filesystem::path& dir, const SimulateArgs& args) {
  SimulationOptions opt;
  opt.progress = progress_bar("simulate " + s.name + " (" + to_string(s.controller) + ")");
  Run run;
  run.result = simulate(s, opt);
  if (opt.progress) std::fprintf(stderr, "\r%*s\r", kProgressBarWidth + 40, "");
  RunReportOptions ro;
  ro.out_dir = dir;
  ro.render_plots = !args.no_plots;
  ro.command_line = command_line(args);
  run.report = write_run_report(s, run.result, ro);
  std::cout << run_report_text(s, run.result, run.report);
  return run;
}

void run_simulate(const SimulateArgs& args, int& exit_code) {
  // Everything is loaded and validated before anything is written.
  Scenario scenario = load_scenario(args.scenario, args.overrides);
  if (args.duration_s) {
    require_positive("--duration", *args.duration_s);
    scenario.duration_s = *args.duration_s;
  }
  scenario.validate();
  const std::filesystem::path out(args.out_dir);
  if (!args.compare) {
    const Run run = run_one(scenario, out, args);
    exit_code = run.result.diverged ? kExitClaimViolated : kExitOk;
    return;
  }
  Scenario adrc = scenario;
  adrc.controller = AttitudeControllerKind::kAdrc;
  Scenario pid = scenario;
  pid.controller = AttitudeControllerKind::kPid;
  adrc.validate();
  pid.validate();
  const Run a = run_one(adrc, out / "adrc", args);
  const Run p = run_one(pid, out / "pid", args);
  const CompareReport cmp =
      write_compare_report(out, scenario, a.result, p.result, a.report.summary, p.report.summary);
  std::cout << "claim " << cmp.claim.id << ": " << to_string(cmp.claim.verdict) << " ("
            << cmp.claim.detail << ")\n"
            << "comparison in " << (out / "compare.md").string() << " and "
            << (out / "compare.json").string() << "\n";
  exit_code = (a.result.diverged || p.result.diverged) ? kExitClaimViolated : kExitOk;
}

}  // namespace

void register_simulate(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand(
      "simulate",
      "Run the closed-loop simulator on a scenario and write trajectory.csv, summary.json and "
      "the paper's Figures 2-6 (PNG) into the output folder.\n"
      "Exit status: 0 the run did not diverge, 1 it diverged (with --compare: either run), 2 "
      "bad input (nothing is written), 3 an I/O or internal failure. The paper's claims are "
      "REPORTED in summary.json (verdict holds / violated / not-judged) but a violated claim "
      "does not change the exit status: simulate reports claims, lyapunov-check judges them.");
  sub->add_option("--scenario", args->scenario, "Scenario name (scenarios/NAME.toml) or TOML file")
      ->capture_default_str();
  sub->add_option("--set", args->overrides,
                  "Override one scenario key, KEY=VALUE (dotted key; repeatable, applied in order)")
      ->allow_extra_args(false);
  sub->add_option("--out", args->out_dir, "Output folder (created; files in it are replaced)")
      ->capture_default_str();
  sub->add_option("--duration", args->duration_s,
                  "Simulated time [s]: shorthand for --set scenario.duration_s=S, applied after "
                  "every --set");
  sub->add_flag("--compare", args->compare,
                "Run ADRC and the PID baseline on the same scenario and disturbances: DIR/adrc, "
                "DIR/pid, DIR/compare.md, DIR/compare.json");
  sub->add_flag("--no-plots", args->no_plots, "Do not render the PNG figures");
  sub->callback([args, &exit_code] { run_simulate(*args, exit_code); });
}

}  // namespace qc::cli
