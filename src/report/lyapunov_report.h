// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The report of `quadcert lyapunov-check`: DIR/lyapunov.json (the options, one entry per claim
/// and axis with its verdict and what backs it, the summary of verdicts and the exit-status
/// rule), the per-line text summary, and the plots (V and V' of the worst trajectory of each
/// plotted claim, the sampled V1' map of the x error system) with their time series under
/// DIR/series/.
///
/// Keys of a claim entry: id, kind, system, axis, statement, verdict, shown, value, threshold,
/// threshold_name, margin (holds / holds-approximately), unit (of value, threshold and margin;
/// "-" for a ratio; absent when the entry has no value), reason (vacuous / not-judged),
/// trajectories_checked, samples_checked, values {...}, note, and "counterexample" (violated)
/// or "worst" (otherwise) {trajectory, time_s, state, value, replay}.

#include <filesystem>
#include <string>
#include <vector>

#include "quadcert/lyapunov/lyapunov_check.h"
#include "quadcert/lyapunov/trajectory_sampling.h"
#include "quadcert/report/verdict_json.h"
#include "quadcert/scenario/scenario.h"

namespace qc {

/// The exit-status rule of lyapunov-check, as written into lyapunov.json and --help.
inline constexpr const char* kLyapunovExitRule =
    "0 when every entry holds or holds approximately; 1 when an entry is violated, and also "
    "when none is violated but some are vacuous or not-judged (not shown)";

/// One claim entry (see the file comment).
Json claim_entry_to_json(const ClaimEntry& c);

/// The whole lyapunov.json object.
Json lyapunov_json(const Scenario& scenario, const LyapunovCheckOptions& options,
                   const LyapunovInvocation& invocation, const LyapunovCheckResult& result);

/// "holds  thm1.V1dot-negative [ideal-error-system, x]" per entry, with the margin and
/// threshold of holds-approximately, the value and threshold of a violation (each with the
/// entry's unit, or "dimensionless"), the reason of
/// vacuous / not-judged and the note; then the summary line of the counts.
std::string lyapunov_text(const LyapunovCheckResult& result);

/// The gnuplot script of trajectory-INDEX-AXIS.png for entry `c` on trajectory `ref`, reading
/// its replayed series `csv`: V and V' against time; the title gives the verdict, the value and
/// the threshold with their unit and the threshold's name; the counterexample's time (the worst
/// sample's, when not violated) is a vertical line on both panels; when the judged value is
/// the plotted V' (thm1.V1dot-negative on V1', thm2.V3dot-negative-outside-zeta0) the
/// threshold is a horizontal line on the V' panel.
std::string lyapunov_trajectory_script(const ClaimEntry& c, const TrajectoryRef& ref,
                                       const std::filesystem::path& csv);

/// Writes the plots and their series into `dir` (gnuplot must be available). Returns one
/// message per plot that was not rendered (empty when all were).
std::vector<std::string> write_lyapunov_plots(const Scenario& scenario,
                                              const LyapunovCheckOptions& options,
                                              const LyapunovCheckResult& result,
                                              const std::filesystem::path& dir);

}  // namespace qc
