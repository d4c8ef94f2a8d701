// SPDX-License-Identifier: MIT
#include "quadcert/report/verdict_json.h"

#include <cmath>
#include <string>

namespace qc {

Json json_number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

Json counterexample_to_json(const Counterexample& c) {
  Json j;
  j["trajectory"] = c.trajectory ? Json(*c.trajectory) : Json(nullptr);
  j["time_s"] = json_number(c.t_s);
  Json state = Json::object();
  for (const auto& [name, v] : c.state) state[name] = json_number(v);
  j["state"] = state;
  j["value"] = json_number(c.value);
  if (!c.replay.empty()) j["replay"] = c.replay;
  return j;
}

void add_judgement(Json& entry, const Judgement& j, const char* counterexample_key) {
  entry["verdict"] = to_string(j.verdict);
  entry["shown"] = verdict_shows_claim(j.verdict);
  if (!std::isnan(j.value)) entry["value"] = json_number(j.value);
  if (!std::isnan(j.threshold)) entry["threshold"] = json_number(j.threshold);
  if (!j.threshold_name.empty()) entry["threshold_name"] = j.threshold_name;
  if (!std::isnan(j.margin)) entry["margin"] = json_number(j.margin);
  if (!j.reason.empty()) entry["reason"] = j.reason;
  if (j.counterexample) entry[counterexample_key] = counterexample_to_json(*j.counterexample);
}

Json verdict_counts_to_json(const VerdictCounts& counts) {
  Json j;
  j["holds"] = counts.of(Verdict::kHolds);
  j["holds_approximately"] = counts.of(Verdict::kHoldsApproximately);
  j["violated"] = counts.of(Verdict::kViolated);
  j["vacuous"] = counts.of(Verdict::kVacuous);
  j["not_judged"] = counts.of(Verdict::kNotJudged);
  for (Verdict v : {Verdict::kCertified, Verdict::kFalsified, Verdict::kUndecided}) {
    if (counts.of(v) > 0) j[to_string(v)] = counts.of(v);
  }
  j["not_shown"] = counts.not_shown();
  j["total"] = counts.total();
  return j;
}

}  // namespace qc
