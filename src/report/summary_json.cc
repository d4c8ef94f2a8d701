// SPDX-License-Identifier: MIT
#include "quadcert/report/summary_json.h"

#include <cmath>

#include "quadcert/control/attitude.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {

namespace {
/// Indentation of the written JSON: readable, and diffs line by line.
constexpr int kJsonIndent = 2;
}  // namespace

Json claim_to_json(const Claim& claim) {
  Json j;
  j["id"] = claim.id;
  j["statement"] = claim.statement;
  j["verdict"] = to_string(claim.verdict);
  const auto holds = claim.holds();
  j["holds"] = holds ? Json(*holds) : Json(nullptr);
  j["value"] = json_number(claim.value);
  j["threshold"] = json_number(claim.threshold);
  j["unit"] = claim.unit;
  j["detail"] = claim.detail;
  // The judgement's other keys (verdict, value and threshold are written above, in their
  // historical order).
  Json extra;
  add_judgement(extra, claim, "counterexample");
  for (auto it = extra.begin(); it != extra.end(); ++it) {
    if (!j.contains(it.key())) j[it.key()] = *it;
  }
  return j;
}

Json summary_json(const Scenario& scenario, const SimulationResult& result,
                  const std::vector<Claim>& claims, const SummaryContext& context) {
  const SimulationMetrics& m = result.metrics;
  Json j;
  j["scenario"] = scenario.name;
  j["controller"] = to_string(scenario.controller);
  if (scenario.controller == AttitudeControllerKind::kUser) {
    j["user_controller"] = scenario.user_controller.name();  // its factory's name
  }
  j["seed"] = scenario.disturbance.seed;
  j["sample_period_s"] = scenario.sample_period_s;
  j["duration_s"] = scenario.duration_s;  // as requested
  // The run covers a whole number of samples: duration_s / T rounded to the nearest integer.
  j["duration_s_rounded"] = result.planned_duration_s;
  j["samples_planned"] = result.planned_samples;
  j["simulated_s"] = result.simulated_s;
  j["samples"] = m.samples;
  j["diverged"] = result.diverged;
  j["diverged_at_s"] = result.diverged ? json_number(result.diverged_at_s) : Json(nullptr);
  j["diverged_reason"] = result.diverged ? Json(result.diverged_reason) : Json(nullptr);
  const Divergence& d = result.divergence;
  j["diverged_cause"] = result.diverged ? Json(d.cause) : Json(nullptr);
  j["diverged_axis"] = result.diverged && d.axis >= 0 ? Json(axis_name(d.axis)) : Json(nullptr);
  j["diverged_value"] = result.diverged ? json_number(d.value) : Json(nullptr);
  j["diverged_bound"] = result.diverged ? json_number(d.bound) : Json(nullptr);
  j["stopped_at_sample"] =
      result.stopped_at_sample >= 0 ? Json(result.stopped_at_sample) : Json(nullptr);
  j["stopped_at_s"] =
      result.stopped_at_sample >= 0 ? json_number(result.diverged_at_s) : Json(nullptr);
  for (const auto& [name, value] : run_metrics(result)) j[name] = json_number(value);
  // Per axis, from the one list of names (sim/run_metrics.h; "axes.<axis>.<key>").
  Json axes;
  const std::string axes_prefix = "axes.";
  for (const auto& [name, value] : axis_run_metrics(result)) {
    const auto dot = name.find('.', axes_prefix.size());
    axes[name.substr(axes_prefix.size(), dot - axes_prefix.size())][name.substr(dot + 1)] =
        json_number(value);
  }
  j["axes"] = axes;
  j["wall_time_s"] = result.wall_time_s;
  Json claim_list = Json::array();
  for (const auto& c : claims) claim_list.push_back(claim_to_json(c));
  j["claims"] = claim_list;
  if (context.plots) {
    Json plots = Json::object();
    for (const auto& [name, status] : *context.plots) plots[name] = status;
    j["plots"] = plots;
  }
  j["quadcert_version"] = QUADCERT_VERSION;
  j["command_line"] = context.command_line;
  j["scenario_toml"] = scenario_to_toml(scenario);
  return j;
}

std::string summary_json_text(const Json& summary) { return summary.dump(kJsonIndent) + "\n"; }

}  // namespace qc
