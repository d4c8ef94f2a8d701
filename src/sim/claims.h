// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The paper's claims that one simulated run (or one ADRC-versus-PID pair of runs) can judge.
/// Each claim has a verdict of the one vocabulary (core/verdict.h) with what backs it
/// (core/judgement.h: value, named threshold, margin): here holds, violated, or not-judged when
/// the run cannot judge it (too short, a metric undefined). `simulate` only reports these verdicts;
/// `lyapunov-check` is the command that judges the theorems.
///
/// - sim.position-error-after-3s (§5.1): "the position error (x̃1, ỹ1) is no more than 0.02 m
///   after 3 s": value = max over t ≥ 3 s of max(|x̃1|, |ỹ1|) [m], threshold 0.02 m.
/// - sim.fully-actuated (after (12)): "the under-actuated case φ^d = θ^d = π/2 could be
///   circumvented": value = max over the run of the target tilt acos(cos φ^d cos θ^d) [deg],
///   holds iff < 90 deg and min over the run of (τ3 + g) > 0 (the thrust direction of (11)-(12)
///   is defined and points up).
/// - compare.adrc-position-error-below-pid (§5.2): "the x and y position errors based on the
///   proposed methodology are less than those based on closed-loop PID": holds iff ADRC's
///   max_xy_axis_error_after_3s_m and rms_position_error_after_10s_m are both below PID's.

#include <optional>
#include <string>
#include <vector>

#include "quadcert/core/judgement.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// One claim of the paper and what a run found: the verdict with its value, named threshold
/// and margin (the Judgement base; value NaN when not measured), and the claim's words.
struct Claim : Judgement {
  std::string id;         ///< stable identifier, e.g. "sim.position-error-after-3s"
  std::string statement;  ///< the paper's words and where they are
  std::string unit;       ///< unit of value and threshold
  std::string detail;     ///< how the verdict was reached, with the numbers

  /// true when the verdict shows the claim, false when it refutes it, empty otherwise.
  std::optional<bool> holds() const;
};

/// The paper's bound on the position error after 3 s (§5.1) [m].
inline constexpr double kPaperPositionErrorBoundM = 0.02;
/// The time after which that bound is claimed (§5.1) [s].
inline constexpr double kPaperPositionClaimStartS = 3.0;
/// The under-actuated target tilt that (11)-(12) avoid: φ^d = θ^d = π/2 [deg].
inline constexpr double kUnderActuatedTiltDeg = 90.0;

/// The §5.1 position-error claim. Verdict: violated if the run diverged; not judged if it did
/// not reach 3 s (or the metric is undefined); otherwise holds iff value ≤ 0.02 m.
Claim position_error_claim(const SimulationResult& result);

/// The claim after (12) that the under-actuated case is avoided. Not judged without samples;
/// a diverged run is judged over the samples it had (the detail says so).
Claim fully_actuated_claim(const SimulationResult& result);

/// Every claim a single run can judge, in a fixed order.
std::vector<Claim> single_run_claims(const SimulationResult& result);

/// The §5.2 comparison claim from an ADRC run and a PID run of the same scenario.
/// Verdict: violated if the ADRC run diverged; holds if only the PID run diverged (and the ADRC
/// metrics are defined); not judged if both diverged or a metric is undefined (a run shorter
/// than 10 s); otherwise holds iff ADRC's two metrics are both strictly lower. value = ADRC/PID
/// ratio of max_xy_axis_error_after_3s_m, threshold 1.
Claim compare_claim(const SimulationResult& adrc, const SimulationResult& pid);

}  // namespace qc
