// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// `quadcert lyapunov-check`: Theorems 1 and 2 and the ESO condition of the paper evaluated
/// along sampled trajectories (subsystems.h) of three kinds: the idealised error system
/// (7)-(9), the idealised ADRC inner loop (14)-(20) with a bounded ω, and the full closed loop
/// of the simulator (ADRC or PID, with the scenario's disturbances).
///
/// The pieces: options and their policies (lyapunov_options.h), the sampled set-ups and the
/// global trajectory indices (trajectory_sampling.h), the full-loop runs (closed_loop_run.h),
/// the per-claim judgement (claim_judgement.h); this file runs the trajectories on the one
/// thread pool (core/parallel.h) and assembles the result. report/lyapunov_report.h writes it.
///
/// Verdicts (core/verdict.h): holds, violated (with the worst counterexample),
/// holds-approximately (with its named threshold and margin: only the full closed loop and the
/// assumptions), vacuous (no sample in the claim's domain), not-judged (with the reason, e.g. a
/// non-finite evaluation, or no a-priori bound). Results are independent of the thread count:
/// every trajectory is a pure function of (options, scenario, index), and reductions run in
/// index order.

#include <array>
#include <vector>

#include "quadcert/core/judgement.h"
#include "quadcert/lyapunov/claim_judgement.h"
#include "quadcert/lyapunov/lyapunov_options.h"
#include "quadcert/lyapunov/trajectory_sampling.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

struct LyapunovCheckResult {
  std::vector<ClaimEntry> claims;
  std::vector<std::array<double, 3>> heat_points;  ///< (x̃1, x̃2, V1') of the x error system
  long trajectories = 0;
  double wall_time_s = 0.0;
  int threads = 1;
  /// How many entries have each verdict.
  VerdictCounts counts() const;
};

/// Runs the check. Throws InvalidInput for bad options, qc::Interrupted (core/interrupt.h) when
/// a signal arrives (no further job is started).
LyapunovCheckResult run_lyapunov_check(const ClosedLoopSetup& scenario,
                                       const LyapunovCheckOptions& options);

/// Sets the replay command (lyapunov_replay_command) of every counterexample that names a
/// trajectory.
void attach_replay_commands(LyapunovCheckResult& result, const LyapunovInvocation& invocation,
                            const LyapunovCheckOptions& options);

/// Reruns one trajectory and returns its time series as CSV text (header + one row a sample).
std::string replay_trajectory_csv(const ClosedLoopSetup& scenario,
                                  const LyapunovCheckOptions& options, long index);

}  // namespace qc
