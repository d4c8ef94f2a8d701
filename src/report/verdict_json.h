// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// JSON of the one verdict vocabulary (core/verdict.h) and of what backs a verdict
/// (core/judgement.h), shared by summary.json, lyapunov.json and estimators.json.
///
/// Keys written for a judgement (each only when it has a value, so that older readers keep
/// working): "verdict" (the word), "shown" (true when the verdict shows the claim: holds,
/// holds-approximately, certified), "value", "threshold", "threshold_name", "margin", "reason".
/// Non-finite numbers are written as null.

#include <nlohmann/json.hpp>

#include "quadcert/core/judgement.h"

namespace qc {

/// JSON with keys in the order they were written (the files are read by people too).
using Json = nlohmann::ordered_json;

/// `value`, or null when it is NaN or infinite.
Json json_number(double value);

/// {trajectory (null when none), time_s, state {name: value}, value, replay (when set)}.
Json counterexample_to_json(const Counterexample& c);

/// Writes the judgement's keys (see the file comment) into `entry`. The counterexample, when
/// there is one, goes under `counterexample_key` (for example "counterexample" for a violation
/// and "worst" for a verdict that holds).
void add_judgement(Json& entry, const Judgement& j, const char* counterexample_key);

/// {"holds": n, "holds_approximately": n, "violated": n, "vacuous": n, "not_judged": n,
///  "not_shown": n, "total": n} (certified, falsified, undecided only when non-zero).
Json verdict_counts_to_json(const VerdictCounts& counts);

}  // namespace qc
