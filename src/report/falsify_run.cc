// SPDX-License-Identifier: MIT
#include "quadcert/report/falsify_run.h"

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

FalsifyPlan plan_falsify(const FalsifySpec& given, const std::string& problem_file,
                         const SearchOptions& base) {
  FalsifyPlan plan;
  plan.options = base;
  plan.spec = problem_file.empty()
                  ? given
                  : merge_falsify_specs(load_falsify_problem_file(problem_file), given);
  if (plan.spec.method.empty()) plan.spec.method = "all";
  plan.problem = build_falsify_problem(plan.spec);
  if (plan.spec.budget) plan.options.budget = *plan.spec.budget;
  if (plan.spec.seed) plan.options.seed = *plan.spec.seed;
  try {
    plan.options.validate();
    if (plan.spec.method == "all") {
      for (FalsifyMethod m : all_falsify_methods())
        if (method_applies(m, plan.problem)) plan.methods.push_back(m);
    } else {
      const FalsifyMethod m = parse_falsify_method(plan.spec.method);
      if (!method_applies(m, plan.problem)) {
        throw InvalidInput(method_unsupported_reason(m, plan.problem));
      }
      plan.methods.push_back(m);
    }
  } catch (const InvalidInput& e) {
    throw InvalidInput(at_problem_origin(e, plan.spec));  // budget, method: where the file set them
  }
  check_falsify_work(plan.problem, plan.options, plan.methods);
  return plan;
}

std::string falsify_replay_command(const FalsifySpec& s, long budget, std::uint64_t seed,
                                   bool stop_at_counterexample, const std::string& out) {
  std::string cmd = "quadcert falsify --system " + shell_quote(s.system);
  if (!s.axis.empty()) cmd += " --axis " + shell_quote(s.axis);
  cmd +=
      " --objective " + shell_quote(s.objective) + " --class " + shell_quote(s.disturbance_class);
  for (const auto& [k, v] : s.settings) cmd += " --set " + shell_quote(k + "=" + v);
  cmd += " --method " + shell_quote(s.method) + " --budget " + std::to_string(budget) + " --seed " +
         std::to_string(seed);
  if (!s.scenario.empty()) cmd += " --scenario " + shell_quote(s.scenario);
  if (stop_at_counterexample) cmd += " --stop-at-counterexample";
  cmd += " --out " + shell_quote(out);
  return cmd;
}

FalsifyReportInput falsify_report_input(const FalsifyPlan& plan, const std::string& out) {
  FalsifyReportInput in{&plan.problem, &plan.options, plan.spec.method,
                        falsify_replay_command(plan.spec, plan.options.budget, plan.options.seed,
                                               plan.options.stop_at_counterexample, out),
                        ""};
  if (plan.problem.system == FalsifySystem::kClosedLoop) {
    // The replay of a closed-loop search is the simulate run of its best disturbance.
    in.rerun = in.replay;
    in.replay = "quadcert simulate --scenario " + shell_quote(out + "/scenario.toml") +
                " --disturbance-file " + shell_quote(out + "/disturbance.csv") + " --out " +
                shell_quote(out + "/replay") + " --no-plots";
  }
  return in;
}

}  // namespace qc
