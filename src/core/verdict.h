// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The one verdict vocabulary of quadcert, shared by every analysis (simulate's claims,
/// lyapunov-check, estimator-bench, falsify, gain-region). Analyses return these values;
/// report/ turns them into JSON and text.
///
/// Sampling verdicts (a claim judged on the samples an analysis looked at):
///  - holds:               every sample in the claim's domain satisfies it;
///  - violated:            at least one sample does not (the counterexample says where);
///  - holds-approximately: the claim is an approximation (an idealising assumption) and its
///                         measured deviation is within a named threshold (margin = threshold -
///                         deviation >= 0);
///  - vacuous:             no sample fell in the claim's domain, so nothing was shown;
///  - not-judged:          the analysis could not judge it (a non-finite evaluation, a run too
///                         short, no a-priori bound to compare with); the reason says why.
/// Rigorous verdicts (gain-region, over a box of parameters and states):
///  - certified:  proved for every point of the box (the certificate holds the enclosures);
///  - falsified:  a concrete point violates it (re-checked in higher precision);
///  - undecided:  neither, at the configured depth.
/// Sampled verdict over a box (gain-region's `performance`, judged by simulation at grid points):
///  - holds-on-samples: every sampled point satisfies it (the number of samples is reported);
///    never a proof for the box (a violation between samples is not excluded).
/// Search verdicts (falsify): counterexample / none-found-within-budget are reported as
/// falsified / undecided with the search's own words in `reason` (a search never proves).

#include <optional>
#include <string>

namespace qc {

enum class Verdict {
  kHolds,
  kViolated,
  kHoldsApproximately,
  kVacuous,
  kNotJudged,
  kCertified,
  kFalsified,
  kUndecided,
  kHoldsOnSamples,
};

/// "holds", "violated", "holds-approximately", "vacuous", "not-judged", "certified",
/// "falsified", "undecided", "holds-on-samples".
const char* to_string(Verdict v);
/// Inverse of to_string; throws InvalidInput naming the allowed words.
Verdict parse_verdict(const std::string& word);

/// Whether a verdict counts as "shown to hold" (holds, holds-approximately, certified,
/// holds-on-samples: on what was looked at, like holds):
/// vacuous, not-judged and undecided show nothing, violated and falsified show the opposite.
bool verdict_shows_claim(Verdict v);
/// Whether a verdict refutes the claim (violated, falsified).
bool verdict_refutes_claim(Verdict v);

}  // namespace qc
