// SPDX-License-Identifier: MIT
/// @file
/// `quadcert falsify --system NAME [--axis A] --objective NAME --class NAME [--set KEY=VALUE]...
/// [--method NAME|all] [--budget N] [--seed S] [--scenario NAME|FILE] [--problem FILE]
/// [--threads N] [--stop-at-counterexample] [--out DIR] [--no-plots]`: the worst-case search of
/// falsify/search.h. Writes DIR/falsify.json, DIR/disturbance.csv, DIR/response.csv,
/// DIR/history.csv and PNGs (report/falsify_report.h). Exit status 0 when no counterexample was
/// found, 1 when one was (a finding), 2 for bad input (nothing written), 3 when no method produced
/// a value (no verdict then), 130 / 143 when stopped by SIGINT / SIGTERM.

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/report/falsify_report.h"
#include "quadcert/report/falsify_run.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/scenario/falsify_problem.h"

namespace qc::cli {

namespace {

struct FalsifyArgs {
  FalsifySpec spec;
  std::vector<std::string> sets;
  std::string problem_file;
  std::string out = "out/falsify";
  long budget = 0;
  std::string seed = "1";
  std::string threads = "0";  ///< --threads, parsed by parse_threads
  bool stop_at_counterexample = false;
  bool no_plots = false;
};

/// A method's best value for the summary line: "none" without a value, and no number when no
/// evaluation reached the claim's domain (the objective's "unreached" value is not a value).
std::string method_best_text(const MethodResult& m) {
  if (!m.produced_value) return "none";
  if (!m.best.in_domain) return "none in the claim's domain";
  return format_number(m.best_value);
}

int run_falsify_command(FalsifyArgs a, const CLI::App& sub) {
  refuse_mpi_launch("falsify");
  // Everything is parsed and validated before anything is written.
  FalsifySpec given = a.spec;
  for (const auto& s : a.sets) given.settings.push_back(split_falsify_setting(s));
  if (sub.count("--budget") > 0) given.budget = a.budget;
  if (sub.count("--seed") > 0) given.seed = parse_seed(a.seed, "--seed");
  SearchOptions base;
  // The thread count changes no result (falsify/search.h): it is not part of the replay.
  base.threads = parse_threads(a.threads);
  base.stop_at_counterexample = a.stop_at_counterexample;
  const FalsifyPlan plan = plan_falsify(given, a.problem_file, base);
  check_output_folder_writable(a.out, "--out");
  const FalsifyResult result = run_falsify(plan.problem, plan.methods, plan.options);
  const FalsifyReportInput in = falsify_report_input(plan, a.out);
  const OutputFolder folder(a.out);
  const auto plots = write_falsify_outputs(in, result, a.out, !a.no_plots);
  for (const auto& [name, st] : plots) {
    if (st != "rendered") std::cerr << "falsify: " << name << " " << st << "\n";
  }
  for (const auto& m : result.methods) {
    std::cout << to_string(m.method) << ": best " << method_best_text(m) << " after "
              << m.evaluations << " evaluations (" << format_significant(m.wall_time_s, 3) << " s; "
              << m.optimizer_status << (m.error.empty() ? "" : "; error: " + m.error) << ")\n";
  }
  if (result.best_method < 0) {
    // A failed run has no verdict: nothing was evaluated that could back one.
    std::cout << "No verdict: no method produced a value (see the errors above)\nWrote " << a.out
              << "/falsify.json\n"
              << wall_time_line(result.wall_time_s) << "\n";
    return kExitFailure;
  }
  std::cout << "Verdict: " << search_verdict_word(result.verdict) << " (" << result.claim;
  if (!result.reason.empty()) std::cout << "; " << result.reason;
  if (std::isfinite(result.threshold))
    std::cout << ", threshold " << format_number(result.threshold);
  std::cout << ")\nWrote " << a.out << "/falsify.json\n"
            << wall_time_line(result.wall_time_s) << "\n";
  return result.verdict == Verdict::kFalsified ? kExitClaimViolated : kExitOk;
}

}  // namespace

void register_falsify(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<FalsifyArgs>();
  auto* sub = app.add_subcommand(
      "falsify",
      "Search for the worst disturbance of a class (NLopt, Ipopt, CMA-ES, random sampling)");
  sub->footer(
      "Exit status: 0 no counterexample was found within the budget; 1 a counterexample was "
      "found (a finding); 2 bad input (nothing is written); 3 no method produced a value (no "
      "verdict) or an I/O or internal failure; 130 / 143 stopped by SIGINT / SIGTERM.");
  sub->add_option("--system", args->spec.system, "error-system | inner-loop | closed-loop");
  sub->add_option("--axis", args->spec.axis, "x|y|z (error-system), roll|pitch|yaw (inner-loop)");
  sub->add_option("--objective", args->spec.objective,
                  "peak-position-error | v1dot (error-system); peak-eso-error | m1 | v3dot | "
                  "zeta-peak (inner-loop); spec (closed-loop)");
  sub->add_option("--class", args->spec.disturbance_class,
                  "piecewise-constant | piecewise-linear | sinusoids");
  sub->add_option("--set", args->sets,
                  "KEY=VALUE: a class bound or set-up value (repeatable); closed-loop also "
                  "channels=force.x,torque.roll, 'spec=METRIC<=BOUND' or 'spec=STL formula', "
                  "search.NAME=LO,HI");
  sub->add_option(
      "--method", args->spec.method,
      "random | isres | crs2 | direct-l | mlsl | multistart | ipopt | cmaes | all (default all)");
  sub->add_option("--budget", args->budget,
                  "simulations per method (default 500, at most " +
                      format_number(double(kMaxSearchBudget)) + ")");
  sub->add_option("--seed", args->seed, "RNG seed, in [0, 2^64 - 1]")
      ->type_name("UINT")
      ->capture_default_str();
  sub->add_option("--scenario", args->spec.scenario,
                  "scenario name or file for gains and T (closed-loop: the scenario simulated)");
  sub->add_option("--problem", args->problem_file, "TOML problem file (strict keys)");
  sub->add_option("--out", args->out,
                  "output folder (created; checked before the search; the files an earlier "
                  "quadcert run wrote there, listed in DIR/.quadcert-manifest, are removed first)")
      ->capture_default_str();
  add_threads_option(sub, args->threads);
  sub->add_flag("--stop-at-counterexample", args->stop_at_counterexample,
                "stop each method at its first value above the claim's threshold (random: "
                "counted up to it, evaluated in batches of " +
                    std::to_string(SearchOptions{}.random_batch) +
                    "; multistart and ipopt run to the end); the evaluations then count the "
                    "simulations needed to falsify");
  sub->add_flag("--no-plots", args->no_plots, "skip the gnuplot PNGs");
  sub->callback([args, sub, &exit_code] { exit_code = run_falsify_command(*args, *sub); });
}

}  // namespace qc::cli
