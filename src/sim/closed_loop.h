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

#include "quadcert/control/attitude.h"
#include "quadcert/control/position_law.h"
#include "quadcert/control/target_angles.h"
#include "quadcert/control/user_attitude.h"
#include "quadcert/model/vehicle.h"
#include "quadcert/sim/disturbance.h"
#include "quadcert/sim/integrator.h"
#include "quadcert/sim/reference.h"

namespace qc {

/// Initial plant state (the ESO starts at zero, as the notes fix).
struct InitialState {
  std::array<double, 3> position_m{0.0, -5.0, 5.0};
  std::array<double, 3> velocity_m_s{};
  std::array<double, 3> angle_rad{};
  std::array<double, 3> rate_rad_s{};
  void validate(const std::string& prefix = "initial") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const InitialState&) const = default;
};

/// A run stops as diverged when the plant state, or the observer and controller state, leaves
/// these bounds or becomes non-finite (sim/closed_loop.h reports the first cause).
struct DivergenceBounds {
  double max_position_error_m = 50.0;  ///< |position - reference| [m]
  double max_rate_rad_s = 100.0;       ///< any |Euler-angle rate| [rad/s]
  double max_tilt_deg = 90.0;          ///< tilt acos(cosφ cosθ) [deg]
  /// Any |z1| of the ESO (16) [rad/s]. z1 estimates the body rate, which max_rate_rad_s
  /// bounds at 100 rad/s: an estimate ten times beyond any rate the run allows is no estimate.
  double max_observer_rate_rad_s = 1000.0;
  /// Any |z2| of the ESO (17) [rad/s²]. z2 estimates the total disturbance f; the default
  /// rotors give roll/pitch at most L·k_f·Ω_max²/I_x = 0.6 N·m / 2e-3 kg·m² = 300 rad/s² of
  /// angular acceleration, and paper-sim's |f| stays below 1.1 rad/s²: 1e4 rad/s² is more
  /// than 30 times what the vehicle can realise.
  double max_observer_disturbance_rad_s2 = 1.0e4;
  /// Any |commanded torque| u of (20) (ADRC) or of the rate PI (PID) [N·m]. The default rotors
  /// apply at most 0.6 N·m (roll/pitch) and 0.16 N·m (yaw); a command above 10 N·m, more than
  /// 15 times that, no longer describes a control action.
  double max_torque_command_Nm = 10.0;
  void validate(const std::string& prefix = "bounds") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const DivergenceBounds&) const = default;
};

struct OutputOptions {
  int decimation = 10;  ///< trajectory.csv keeps every n-th sample
  void validate(const std::string& prefix = "output") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const OutputOptions&) const = default;
};

/// Most sample periods one run may have (ClosedLoopSetup::validate): 1e8 samples take about a
/// minute at the simulator's 2000x real time (README, Benchmarks), 1e5 s at T = 1 ms.
inline constexpr double kMaxSetupSamples = 1e8;
/// Most logged rows (duration / (T · output.decimation)) one run may keep: a row takes about
/// 0.5 kB in memory and 0.8 kB in trajectory.csv, so 1e6 rows are 0.5 GB and 0.8 GB (10^4 s of
/// paper-sim at the default decimation 10).
inline constexpr double kMaxSetupLoggedRows = 1e6;

/// Everything one closed-loop run needs: the vehicle, the controller and its gains, the
/// reference, the initial state, the integrator, the disturbances, the divergence bounds and
/// the log decimation. qc::Scenario (scenario/scenario.h) is this set-up plus a file's name
/// and description; the simulator sees only the set-up.
struct ClosedLoopSetup {
  double duration_s = 40.0;
  double sample_period_s = 0.001;
  VehicleParams vehicle{};
  PositionGains position{};
  TargetAngleForm target_angle_form = TargetAngleForm::kExact;
  AttitudeControllerKind controller = AttitudeControllerKind::kAdrc;
  std::array<AdrcAxisParams, 3> adrc = table2_adrc_params();
  std::array<PidAxisParams, 3> pid = default_pid_params();
  ReferenceParams reference{};
  InitialState initial{};
  IntegratorOptions integrator{};
  DisturbanceParams disturbance{};
  DivergenceBounds bounds{};
  OutputOptions output{};
  /// The user's attitude controller when `controller` is kUser (control/user_attitude.h; set
  /// both with qc::set_user_controller). Not a scenario key: a scenario file cannot name C++
  /// code, so a set-up read from a file never has one.
  UserControllerFactory user_controller{};

  /// Throws InvalidInput naming the scenario key, its value and the allowed range (and when
  /// `controller` is kUser without a user_controller, or a user_controller is set for another
  /// controller).
  void validate() const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const ClosedLoopSetup&) const = default;
};

/// Makes `setup` run the user's controller: controller = kUser and user_controller =
/// `factory` (throws InvalidInput when `factory` is empty). Everything else (the position
/// laws, target angles, plant, disturbances, bounds) stays `setup`'s.
void set_user_controller(ClosedLoopSetup& setup, UserControllerFactory factory);

/// The paper's §5.1 simulation set-up (the defaults: ClosedLoopSetup{}).
ClosedLoopSetup paper_sim_setup();
/// The paper's §5.2 experiment set-up with the notes' defaults: T = 2 ms, 70 s, a circle of
/// radius 3 m about (5, 5) at 2 m, constant yaw 0, starting at (5, 8, 2) m. The scenario
/// presets (scenario/scenario.h) add their names to these two.
ClosedLoopSetup paper_experiment_setup();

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

/// Samples between two polls for an interrupt in simulate() (about 0.5 ms of computation).
inline constexpr long kSimulateInterruptPollSamples = 1024;

struct SimulationOptions {
  bool keep_log = true;  ///< store decimated records in the result
  /// Optional, called at every sample the metrics cover (not at the one at which a diverged
  /// run stopped, which is only logged).
  SampleObserver observer{};
  std::function<void(double)> progress{};  ///< optional, called with fraction done
  /// Optional (not owned): a force/torque series added on top of the scenario's disturbances
  /// (sim/disturbance.h DisturbanceSeries; its T must be the scenario's).
  const DisturbanceSeries* added_disturbance = nullptr;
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

/// Tilt of the body z axis from the vertical, acos(cosφ cosθ) [rad].
double tilt_rad(double roll, double pitch);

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
  /// The run as planned: sample_count(scenario) samples, planned_samples·T seconds (the
  /// scenario's duration rounded to a whole number of samples).
  long planned_samples = 0;
  double planned_duration_s = 0.0;
  double wall_time_s = 0.0;
};

/// The number of samples of a run: duration_s / T rounded to the nearest integer (halves away
/// from zero), at least 1 (ClosedLoopSetup::validate asks duration_s >= T).
long sample_count(const ClosedLoopSetup& setup);

/// Runs the closed loop of `setup` (a qc::Scenario is one). Throws InvalidInput for an invalid
/// set-up, and qc::Interrupted (core/interrupt.h) when a signal arrives (polled every
/// kSimulateInterruptPollSamples samples).
SimulationResult simulate(const ClosedLoopSetup& setup, const SimulationOptions& options = {});

/// The plant parameters after mismatch (nominal × scale).
VehicleParams true_vehicle(const ClosedLoopSetup& setup);

}  // namespace qc
