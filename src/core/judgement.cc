// SPDX-License-Identifier: MIT
#include "quadcert/core/judgement.h"

#include <cmath>

namespace qc {

namespace {

Judgement compared(double value, double threshold, std::string name) {
  Judgement j;
  j.value = value;
  j.threshold = threshold;
  j.threshold_name = std::move(name);
  return j;
}

constexpr Verdict kAllVerdicts[] = {
    Verdict::kHolds,     Verdict::kHoldsApproximately, Verdict::kViolated,  Verdict::kVacuous,
    Verdict::kNotJudged, Verdict::kCertified,          Verdict::kFalsified, Verdict::kUndecided};

}  // namespace

Judgement judge_at_most(double value, double threshold, std::string threshold_name,
                        Verdict within) {
  Judgement j = compared(value, threshold, std::move(threshold_name));
  if (!std::isfinite(value) || std::isnan(threshold)) {
    j.verdict = Verdict::kNotJudged;
    j.reason = kNonFiniteEvaluation;
  } else if (value <= threshold) {
    j.verdict = within;
    j.margin = threshold - value;
  } else {
    j.verdict = Verdict::kViolated;
  }
  return j;
}

Judgement judge_below(double value, double threshold, std::string threshold_name) {
  Judgement j = judge_at_most(value, threshold, std::move(threshold_name));
  if (j.verdict == Verdict::kHolds && !(value < threshold)) {
    j.verdict = Verdict::kViolated;
    j.margin = std::numeric_limits<double>::quiet_NaN();
  }
  return j;
}

Judgement judge_above(double value, double threshold, std::string threshold_name) {
  Judgement j = compared(value, threshold, std::move(threshold_name));
  if (!std::isfinite(value) || std::isnan(threshold)) {
    j.verdict = Verdict::kNotJudged;
    j.reason = kNonFiniteEvaluation;
  } else if (value > threshold) {
    j.verdict = Verdict::kHolds;
    j.margin = value - threshold;
  } else {
    j.verdict = Verdict::kViolated;
  }
  return j;
}

Judgement vacuous(std::string reason) {
  Judgement j;
  j.verdict = Verdict::kVacuous;
  j.reason = std::move(reason);
  return j;
}

Judgement not_judged(std::string reason) {
  Judgement j;
  j.verdict = Verdict::kNotJudged;
  j.reason = std::move(reason);
  return j;
}

void VerdictCounts::add(Verdict v) { ++count[static_cast<std::size_t>(v)]; }

long VerdictCounts::of(Verdict v) const { return count[static_cast<std::size_t>(v)]; }

long VerdictCounts::total() const {
  long n = 0;
  for (long c : count) n += c;
  return n;
}

long VerdictCounts::not_shown() const {
  return of(Verdict::kVacuous) + of(Verdict::kNotJudged) + of(Verdict::kUndecided);
}

long VerdictCounts::refuted() const { return of(Verdict::kViolated) + of(Verdict::kFalsified); }

bool VerdictCounts::all_shown() const { return total() > 0 && not_shown() == 0 && refuted() == 0; }

std::string VerdictCounts::text() const {
  std::string s;
  for (Verdict v : kAllVerdicts) {
    if (of(v) == 0) continue;
    s += (s.empty() ? "" : ", ") + std::string(to_string(v)) + " " + std::to_string(of(v));
  }
  return s.empty() ? "no entries" : s;
}

}  // namespace qc
