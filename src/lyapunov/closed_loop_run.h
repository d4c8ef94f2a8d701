// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// One full closed-loop run of the simulator (sim/closed_loop.h) read as lyapunov-check reads
/// it: per position axis V1 and its derivative along the realised acceleration (central
/// difference of the velocity), the closed form the proof of Theorem 1 claims, and the
/// deviation of the realised acceleration from τ (Theorem 1's ideal attitude); per attitude
/// axis (ADRC) the Theorem 2 series of subsystems.h.

#include <array>
#include <string>
#include <vector>

#include "quadcert/lyapunov/lyapunov_options.h"
#include "quadcert/lyapunov/subsystems.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// One position axis along the full loop.
struct PositionRow {
  double t, e1, e2, accel_ref, tau, vel;
};

struct ClosedLoopRun {
  bool diverged = false;
  double diverged_at_s = kNaN;
  std::string reason;  ///< the simulator's sentence
  std::string cause;   ///< the simulator's first cause (sim/closed_loop.h Divergence)
  std::array<ErrorSystemStats, 3> v1{};  ///< dot_along = ∇V1·(x̃2, actual accel - ẍ^d)
  std::array<double, 3> accel_err_max{}, accel_err_rms{};
  std::array<MaxTracker, 3> accel_err_at{};
  std::array<bool, 3> accel_finite{true, true, true};  ///< every |a - τ| finite
  std::array<InnerLoopStats, 3> inner{};
  bool adrc = true;
  long samples = 0;
};

struct ClosedLoopSeries {
  std::array<std::vector<PositionRow>, 3> pos;
  std::array<std::vector<InnerSeriesRow>, 3> att;
  std::array<std::vector<std::array<double, 3>>, 3> v1;  // V1, V1' actual, V1' closed form
  std::array<std::vector<double>, 3> v1_diff;
};

/// Runs closed-loop trajectory `j` (closed_loop_setup of trajectory_sampling.h) and judges
/// nothing: returns what the claims need. `keep` (optional) receives the time series.
ClosedLoopRun run_closed_loop(const ClosedLoopSetup& base, const LyapunovCheckOptions& o, long j,
                              ClosedLoopSeries* keep = nullptr);

}  // namespace qc
