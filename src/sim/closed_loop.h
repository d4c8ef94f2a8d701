// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The reference closed-loop simulator: plant (1)-(6) with rotor allocation and clamping, the
/// controller of Figure 1 sampled every T with zero-order hold, the plant integrated
/// continuously between samples (shared/paper-notes.md §3, "sampled-data timing").
///
/// At sample k (t_k = kT): measure (with noise if configured); the controller computes the
/// command from ESO state z[k] and updates the ESO to z[k+1]; allocate and clamp; compute the
/// true total disturbance f[k]; record; integrate the plant over [t_k, t_k + T].
///
/// True total disturbance of axis i (notes §3): the plant's angular acceleration at t_k under
/// the inputs applied over [t_k, t_k+1), minus b0·u[k] with u[k] the commanded torque.

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "scenario/scenario.h"

namespace qc {

/// Everything known at one sample.
struct SampleRecord {
  double t_s = 0.0;
  std::array<double, 12> state{};  ///< plant state (see model/plant.h StateIndex)
  std::array<double, 3> ref_position_m{};
  std::array<double, 3> ref_velocity_m_s{};
  std::array<double, 3> ref_accel_m_s2{};
  std::array<double, 3> virtual_accel{};      ///< τ1, τ2, τ3 [m/s²]
  double thrust_cmd_N = 0.0;                  ///< commanded F = m·u1
  std::array<double, 3> target_angle_rad{};   ///< φ^d, θ^d, ψ^d
  std::array<double, 3> rate_ref_rad_s{};     ///< v of (24) per axis
  std::array<double, 3> z1{};                 ///< ESO z1[k] per axis (NaN for PID)
  std::array<double, 3> z2{};                 ///< ESO z2[k] per axis (NaN for PID)
  std::array<double, 3> f_true{};             ///< true total disturbance per axis [rad/s²]
  std::array<double, 3> torque_cmd_Nm{};      ///< u of (20) per axis
  std::array<double, 3> torque_applied_Nm{};  ///< after clamping
  double thrust_applied_N = 0.0;
  std::array<double, 4> rotor_speed_rad_s{};
  bool saturated = false;
  std::array<double, 3> ext_force_N{};
  std::array<double, 3> ext_torque_Nm{};
  std::array<double, 3> measured_angle_rad{};
  std::array<double, 3> measured_rate_rad_s{};
};

/// Called at every sample (not decimated): hooks for checkers that must not store the run.
using SampleObserver = std::function<void(const SampleRecord&)>;

struct SimulationOptions {
  bool keep_log = true;  ///< store decimated records in the result
  /// Optional, called at every sample the metrics cover (not at the one at which a diverged
  /// run stopped, which is only logged).
  SampleObserver observer{};
  std::function<void(double)> progress{};  ///< optional, called with fraction done
};

/// Metrics over every sample of the run (not the decimated log).
struct SimulationMetrics {
  double position_error_at_3s_m = std::numeric_limits<double>::quiet_NaN();
  double max_position_error_after_3s_m = std::numeric_limits<double>::quiet_NaN();
  double max_xy_axis_error_after_3s_m = std::numeric_limits<double>::quiet_NaN();
  double rms_position_error_after_10s_m = std::numeric_limits<double>::quiet_NaN();
  double max_tilt_deg = 0.0;
  double max_target_tilt_deg = 0.0;
  double min_vertical_accel_command_m_s2 = std::numeric_limits<double>::infinity();  // τ3 + g
  double rotor_saturation_fraction = 0.0;
  std::array<double, 3> rms_angle_error_rad{};     ///< target - angle, after 3 s
  std::array<double, 3> rms_eso_error_after_1s{};  ///< z2 - f after 1 s (NaN for PID)
  std::array<double, 3> max_abs_f{};               ///< max |f| over the run
  std::array<double, 3> rms_torque_Nm{};
  double rms_accel_error_m_s2 = std::numeric_limits<double>::quiet_NaN();  ///< after 3 s
  long samples = 0;
};

/// What stopped a run: the first bound (scenario [bounds]) exceeded, or the first non-finite
/// value, in the order plant state, observer, commanded torque. Causes (the `cause` word):
/// "plant-not-finite", "position-error", "rate", "tilt" (plant, checked on the state at the
/// sample), "observer-not-finite", "observer-rate" (|z1|), "observer-disturbance" (|z2|),
/// "torque-not-finite", "torque-command" (|u|) (controller, checked on the observer state z[k]
/// and command u[k] of the sample), and "integration" (the integrator failed over the interval
/// after the sample).
struct Divergence {
  std::string cause;
  int axis = -1;  ///< the attitude axis (0 roll, 1 pitch, 2 yaw) or -1 for the whole state
  double value = std::numeric_limits<double>::quiet_NaN();  ///< the offending value (SI units)
  double bound = std::numeric_limits<double>::quiet_NaN();  ///< the bound it exceeded
  std::string reason;                                       ///< a sentence with the numbers
};

/// Checks the state of sample `r` against `b` (see Divergence for the order of causes).
/// `observer` says whether r.z1, r.z2 are an ESO's (ADRC) or unused (PID: NaN by design).
/// Returns an empty cause when every value is finite and inside its bound.
Divergence check_divergence(const DivergenceBounds& b, const SampleRecord& r, bool observer);

struct SimulationResult {
  /// Decimated records (scenario.output.decimation); when the run stopped early, the sample
  /// at which it stopped is the last record whatever the decimation.
  std::vector<SampleRecord> log;
  /// Metrics over the samples before the one at which a diverged run stopped.
  SimulationMetrics metrics;
  bool diverged = false;
  double diverged_at_s = std::numeric_limits<double>::quiet_NaN();
  std::string diverged_reason;
  Divergence divergence;        ///< the first cause (empty when the run did not diverge)
  long stopped_at_sample = -1;  ///< index k of the sample at which the run stopped, or -1
  double simulated_s = 0.0;
  double wall_time_s = 0.0;
};

/// Runs the closed loop of `scenario`. Throws InvalidInput for an invalid scenario.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options = {});

/// The plant parameters after mismatch (nominal × scale).
VehicleParams true_vehicle(const Scenario& scenario);

}  // namespace qc
