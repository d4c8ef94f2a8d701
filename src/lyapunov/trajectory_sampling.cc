// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/trajectory_sampling.h"

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {

namespace {
/// Sampler streams (the random sampler's seed mixing) of the three kinds of trajectory.
constexpr std::uint64_t kStreamError = 1, kStreamInner = 4, kStreamClosed = 7;
}  // namespace

long total_trajectories(const LyapunovCheckOptions& o) {
  return 6 * o.samples + o.closed_loop_samples + long(o.worst_case_runs.size());
}

TrajectoryRef locate_trajectory(const LyapunovCheckOptions& o, long index) {
  require(index >= 0 && index < total_trajectories(o), "--replay", index,
          "in [0, " + std::to_string(total_trajectories(o)) + ") for these --samples");
  const long n = o.samples;
  if (index < 3 * n) return {TrajectoryRef::kErrorSystem, int(index / n), index % n};
  if (index < 6 * n)
    return {TrajectoryRef::kInnerLoop, int((index - 3 * n) / n), (index - 3 * n) % n};
  if (index < 6 * n + o.closed_loop_samples) return {TrajectoryRef::kClosedLoop, 0, index - 6 * n};
  const long w = index - 6 * n - o.closed_loop_samples;
  return {TrajectoryRef::kWorstCase, o.worst_case_runs[std::size_t(w)].run.axis, w};
}

ErrorSystemRun error_system_run(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, int axis,
                                long j) {
  const auto u =
      unit_sample(o.sampler, o.seed, kStreamError + std::uint64_t(axis), std::uint64_t(j), 2);
  ErrorSystemRun r;
  r.gains = s.position.axis[axis];
  r.e1_0 = o.boxes.error_e1.at(u[0]);
  r.e2_0 = o.boxes.error_e2.at(u[1]);
  r.step_s = o.error_step_s > 0.0 ? o.error_step_s : s.sample_period_s;
  r.horizon_s = o.error_horizon_s;
  r.accel_perturbation = o.accel_perturbation;
  r.origin_radius = o.origin_radius;
  r.trajectory = long(axis) * o.samples + j;
  return r;
}

InnerLoopRun inner_loop_run(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, int axis,
                            long j) {
  // Coordinates: x1, f0, v amplitude, v frequency, v phase, b scale, then per ω component
  // amplitude, frequency, phase.
  const int dim = 6 + 3 * o.omega_components;
  const auto u =
      unit_sample(o.sampler, o.seed, kStreamInner + std::uint64_t(axis), std::uint64_t(j), dim);
  const auto& b = o.boxes;
  InnerLoopRun r;
  r.axis = axis;
  r.params = s.adrc[axis];
  r.sample_period_s = s.sample_period_s;
  r.horizon_s = o.inner_horizon_s;
  r.settle_s = o.inner_settle_s;
  r.x1_0 = b.inner_x1.at(u[0]);
  r.disturbance.f0 = b.inner_f0.at(u[1]);
  r.v_amplitude = b.inner_v_amplitude.at(u[2]);
  r.v_frequency_hz = b.inner_v_frequency.at(u[3]);
  r.v_phase_rad = 2.0 * kPi * u[4];
  r.b_true = r.params.eso.b0 * b.inner_b_scale.at(u[5]);
  for (int c = 0; c < o.omega_components; ++c) {
    r.disturbance.amplitude.push_back(b.inner_omega_amplitude.at(u[6 + 3 * c]));
    r.disturbance.frequency_hz.push_back(b.inner_omega_frequency.at(u[7 + 3 * c]));
    r.disturbance.phase_rad.push_back(2.0 * kPi * u[8 + 3 * c]);
  }
  r.zeta0_target = o.zeta0;
  r.trajectory = 3 * o.samples + long(axis) * o.samples + j;
  return r;
}

ClosedLoopSetup closed_loop_setup(const ClosedLoopSetup& s, const LyapunovCheckOptions& o, long j) {
  ClosedLoopSetup c = s;
  c.duration_s = o.closed_horizon_s;
  if (j == 0) return c;  // the scenario's own initial state and disturbance seed
  const auto u = unit_sample(o.sampler, o.seed, kStreamClosed, std::uint64_t(j - 1), 12);
  for (int i = 0; i < 3; ++i) {
    c.initial.position_m[i] += o.boxes.closed_position.at(u[i]);
    c.initial.velocity_m_s[i] += o.boxes.closed_velocity.at(u[3 + i]);
    c.initial.angle_rad[i] += o.boxes.closed_angle.at(u[6 + i]);
    c.initial.rate_rad_s[i] += o.boxes.closed_rate.at(u[9 + i]);
  }
  c.disturbance.seed = derive_seed(o.seed, kStreamClosed, std::uint64_t(j));
  return c;
}

}  // namespace qc
