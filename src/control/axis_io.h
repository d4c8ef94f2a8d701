// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What an attitude controller sees and returns per axis at a sample, on scalar `S`: the
/// measurement (target angle ρ, angle, rate) and the command (torque u with the telemetry v,
/// z1, z2). Shared by the built-in controllers (control/attitude.h) and a user's own
/// (control/user_attitude.h).

namespace qc {

/// One axis's measurement and target.
template <class S>
struct AxisMeasurementOf {
  S target_rad{};  ///< ρ: target angle [rad]
  S angle_rad{};   ///< measured angle [rad]
  S rate_rad_s{};  ///< measured angle rate (x1 of (13)) [rad/s]
};
using AxisMeasurement = AxisMeasurementOf<double>;

/// One axis's command and telemetry.
template <class S>
struct AxisCommandOf {
  S torque_Nm{};       ///< u of (20), the commanded torque [N·m]
  S rate_ref_rad_s{};  ///< v of (24) [rad/s]
  S z1{};              ///< ESO z1[k] used for this command (NaN for PID) [rad/s]
  S z2{};              ///< ESO z2[k] used for this command (NaN for PID) [rad/s²]
};
using AxisCommand = AxisCommandOf<double>;

}  // namespace qc
