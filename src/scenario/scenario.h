// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A scenario: every parameter of one closed-loop run, as plain value types with the defaults
/// of shared/paper-notes.md. A default-constructed Scenario is the paper's §5.1 simulation
/// ("paper-sim") with the Table 1 and Table 2 gains. Scenario files (TOML) map onto this struct
/// key by key: see scenario/scenario_toml.h.

#include <array>
#include <cstdint>
#include <string>

#include "control/attitude.h"
#include "control/position_law.h"
#include "control/target_angles.h"
#include "model/vehicle.h"
#include "sim/disturbance.h"
#include "sim/reference.h"

namespace qc {

/// How the plant is integrated between controller samples.
enum class IntegratorMethod { kRk4, kDopri5 };
IntegratorMethod parse_integrator_method(const std::string& name);
std::string to_string(IntegratorMethod method);

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kRk4;
  int substeps = 1;       ///< RK4 steps per sample period (fixed step T/substeps)
  double abs_tol = 1e-9;  ///< dopri5 absolute tolerance
  double rel_tol = 1e-9;  ///< dopri5 relative tolerance
  void validate(const std::string& prefix = "integrator") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const IntegratorOptions&) const = default;
};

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

struct Scenario {
  std::string name = "paper-sim";
  std::string description = "Paper section 5.1: circle of radius 5 m at 5 m height, T = 1 ms";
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

  /// Throws InvalidInput naming the scenario key, its value and the allowed range.
  void validate() const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const Scenario&) const = default;
};

/// The paper's §5.1 scenario (same as Scenario{}).
Scenario paper_sim_scenario();
/// The paper's §5.2 experiment scenario with the notes' defaults (T = 2 ms, 70 s).
Scenario paper_experiment_scenario();

}  // namespace qc
