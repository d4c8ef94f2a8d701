// SPDX-License-Identifier: MIT
#include "quadcert/core/verdict.h"

#include <array>
#include <utility>

#include "quadcert/core/error.h"

namespace qc {

namespace {
constexpr std::array<std::pair<Verdict, const char*>, 9> kWords{{
    {Verdict::kHolds, "holds"},
    {Verdict::kViolated, "violated"},
    {Verdict::kHoldsApproximately, "holds-approximately"},
    {Verdict::kVacuous, "vacuous"},
    {Verdict::kNotJudged, "not-judged"},
    {Verdict::kCertified, "certified"},
    {Verdict::kFalsified, "falsified"},
    {Verdict::kUndecided, "undecided"},
    {Verdict::kHoldsOnSamples, "holds-on-samples"},
}};
}  // namespace

const char* to_string(Verdict v) {
  for (const auto& [verdict, word] : kWords) {
    if (verdict == v) return word;
  }
  throw InvalidInput("to_string(Verdict): value out of range");
}

Verdict parse_verdict(const std::string& word) {
  std::string allowed;
  for (const auto& [verdict, w] : kWords) {
    if (word == w) return verdict;
    allowed += (allowed.empty() ? "" : ", ") + std::string(w);
  }
  throw InvalidInput("verdict '" + word + "': must be one of " + allowed);
}

bool verdict_shows_claim(Verdict v) {
  return v == Verdict::kHolds || v == Verdict::kHoldsApproximately || v == Verdict::kCertified ||
         v == Verdict::kHoldsOnSamples;
}

bool verdict_refutes_claim(Verdict v) {
  return v == Verdict::kViolated || v == Verdict::kFalsified;
}

}  // namespace qc
