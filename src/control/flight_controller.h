// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The whole controller of Figure 1: position laws (9), (10) and the z law -> target angles
/// (11), (12) and thrust -> attitude controller (24) + ADRC (16)-(17), (20) or PID.
/// I/O-free: `step(measurement, reference) -> command`.

#include <array>
#include <utility>

#include "control/attitude.h"
#include "control/position_law.h"
#include "control/target_angles.h"
#include "model/rotors.h"

namespace qc {

/// What the controller measures at a sample.
struct FlightMeasurement {
  std::array<double, 3> position_m{};
  std::array<double, 3> velocity_m_s{};
  std::array<double, 3> angle_rad{};   ///< φ, θ, ψ
  std::array<double, 3> rate_rad_s{};  ///< φ̇, θ̇, ψ̇
};

/// The reference at a sample.
struct FlightReference {
  std::array<double, 3> position_m{};
  std::array<double, 3> velocity_m_s{};
  std::array<double, 3> accel_m_s2{};
  double yaw_rad = 0.0;  ///< ψ^d
};

/// The command and everything the controller computed on the way.
struct FlightCommand {
  Wrench<double> wrench{};                ///< commanded thrust F = m·u1 and torques
  std::array<double, 3> virtual_accel{};  ///< τ1, τ2, τ3 [m/s²]
  double thrust_accel = 0.0;              ///< u1 [m/s²]
  std::array<double, 3> target_angle_rad{};
  std::array<AxisCommand, 3> axis{};
};

struct FlightControllerParams {
  PositionGains position{};
  double nominal_mass_kg = 0.5;  ///< m used for F = m·u1 [kg]
  double gravity_m_s2 = 9.81;    ///< g used by the controller [m/s²]
  TargetAngleForm target_angle_form = TargetAngleForm::kExact;
};

class FlightController {
 public:
  /// Throws InvalidInput for invalid position gains, mass or gravity.
  FlightController(const FlightControllerParams& params, AttitudeController attitude);
  void reset();
  FlightCommand step(const FlightMeasurement& m, const FlightReference& r);
  const FlightControllerParams& params() const { return params_; }
  const AttitudeController& attitude() const { return attitude_; }

 private:
  FlightControllerParams params_;
  AttitudeController attitude_;
};

}  // namespace qc
