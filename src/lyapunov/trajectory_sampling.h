// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The sampled trajectories of lyapunov-check: where a global trajectory index points, and the
/// set-up of each trajectory (initial state and disturbance drawn from the boxes by the
/// sampler). Trajectory indices (what --replay takes) are global and do not depend on
/// --trajectory:
///   [0, 3N)        error system, axis x, y, z (N = samples per axis)
///   [3N, 6N)       inner loop, axis roll, pitch, yaw
///   [6N, 6N + C)   full closed loop (C = closed_loop_samples; index 6N is the scenario's own
///                  initial state and disturbance seed, the others are perturbed)
///   [6N + C, ...)  the inner-loop trajectories of the worst-case search (options.worst_case_runs)
/// Each set-up is a pure function of (scenario, options, index).

#include "quadcert/lyapunov/lyapunov_options.h"
#include "quadcert/lyapunov/subsystems.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// Where a global trajectory index points.
struct TrajectoryRef {
  enum Kind { kErrorSystem, kInnerLoop, kClosedLoop, kWorstCase } kind;
  int axis;  ///< 0..2 (unused for the closed loop)
  long j;    ///< index within its kind and axis (kWorstCase: into options.worst_case_runs)
};
/// Throws InvalidInput if the index is out of range for the options.
TrajectoryRef locate_trajectory(const LyapunovCheckOptions& options, long index);
long total_trajectories(const LyapunovCheckOptions& options);

/// The sampled set-ups of one trajectory (exposed for replay and tests).
ErrorSystemRun error_system_run(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, int axis,
                                long j);
InnerLoopRun inner_loop_run(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, int axis,
                            long j);
ClosedLoopSetup closed_loop_setup(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, long j);

}  // namespace qc
