// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What backs a verdict (core/verdict.h): the measured value and the named threshold it was
/// compared with, the margin, the counterexample (or the worst sample) and, for a verdict that
/// shows nothing (vacuous, not-judged), the reason. Every analysis result holds these values;
/// report/verdict_json.h turns them into JSON.
///
/// The judging helpers keep one rule everywhere: a non-finite measured value is never a verdict
/// on the claim but `not-judged` with the reason kNonFiniteEvaluation, and a claim whose domain
/// had no sample is `vacuous` (it shows nothing).

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "quadcert/core/verdict.h"

namespace qc {

/// The reason of a `not-judged` verdict whose evaluation overflowed or produced NaN.
inline constexpr const char* kNonFiniteEvaluation = "non-finite evaluation";

/// A sample where a claim fails (or its worst sample): time, state, the judged value there and
/// the command that replays it.
struct Counterexample {
  std::optional<long> trajectory;  ///< none for a claim about gains or a single run
  double t_s = std::numeric_limits<double>::quiet_NaN();    ///< time of the sample [s]
  std::vector<std::pair<std::string, double>> state;        ///< named coordinates (SI units)
  double value = std::numeric_limits<double>::quiet_NaN();  ///< the judged value there
  std::string replay;  ///< command line that reruns it (empty when none)
};

/// A verdict and what backs it.
struct Judgement {
  Verdict verdict = Verdict::kNotJudged;
  /// The measured quantity compared with the threshold (NaN when none was measured).
  double value = std::numeric_limits<double>::quiet_NaN();
  /// The bound it was compared with (NaN when the claim has no threshold).
  double threshold = std::numeric_limits<double>::quiet_NaN();
  std::string threshold_name;  ///< what the threshold is and where it comes from
  /// threshold - value (>= 0) for holds / holds-approximately against an upper threshold; the
  /// claim's own margin where it defines one; NaN otherwise.
  double margin = std::numeric_limits<double>::quiet_NaN();
  std::string reason;  ///< why vacuous / not-judged (empty otherwise)
  /// The counterexample of a violation, or the worst sample of a verdict that holds.
  std::optional<Counterexample> counterexample;
};

/// value <= threshold gives `within` (holds, or holds-approximately for an idealising
/// assumption) with margin threshold - value; value > threshold gives violated; a non-finite
/// value (or threshold) gives not-judged with reason kNonFiniteEvaluation.
Judgement judge_at_most(double value, double threshold, std::string threshold_name,
                        Verdict within = Verdict::kHolds);

/// value < threshold (strict) gives holds with margin threshold - value, otherwise as
/// judge_at_most.
Judgement judge_below(double value, double threshold, std::string threshold_name);

/// value > threshold (strict) gives holds with margin value - threshold, value <= threshold
/// violated, non-finite not-judged.
Judgement judge_above(double value, double threshold, std::string threshold_name);

/// A claim whose domain had no sample: nothing was shown.
Judgement vacuous(std::string reason);
/// A claim the analysis could not judge, with the reason.
Judgement not_judged(std::string reason);

/// How many entries have each verdict, and the exit-status rule of the analyses built on it.
struct VerdictCounts {
  std::array<long, 8> count{};  ///< indexed by the Verdict's value
  void add(Verdict v);
  long of(Verdict v) const;
  long total() const;
  /// Entries that show nothing (vacuous, not-judged, undecided).
  long not_shown() const;
  /// Entries that refute their claim (violated, falsified).
  long refuted() const;
  /// Every entry holds, holds approximately or is certified (and there is at least one).
  bool all_shown() const;
  /// "holds 20, holds-approximately 3, violated 15, vacuous 5, not-judged 1": the non-zero
  /// counts in the vocabulary's order.
  std::string text() const;
};

}  // namespace qc
