// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The whole controller of Figure 1: position laws (9), (10) and the z law -> target angles
/// (11), (12) and thrust -> attitude controller (24) + ADRC (16)-(17), (20) or PID.
/// I/O-free: `step(measurement, reference) -> command`.
///
/// Written once on the scalar type `S` of the measurements, the controller state and the
/// command (qc::FlightController is the `double` instantiation the simulator runs; qc::AutoDiff
/// gives derivatives of the command, qc::Interval encloses it over a box of measurements). The
/// position gains, mass and gravity stay `double`; the attitude gains are those of the
/// AttitudeControllerOf<S> it is given. The reference is `double` on every scalar (the
/// trajectory is known exactly).

#include <array>
#include <string>
#include <utility>

#include "quadcert/control/attitude.h"
#include "quadcert/control/position_law.h"
#include "quadcert/control/target_angles.h"
#include "quadcert/model/rotors.h"

namespace qc {

/// What the controller measures at a sample, on scalar `S`.
template <class S>
struct FlightMeasurementOf {
  std::array<S, 3> position_m{};
  std::array<S, 3> velocity_m_s{};
  std::array<S, 3> angle_rad{};   ///< φ, θ, ψ
  std::array<S, 3> rate_rad_s{};  ///< φ̇, θ̇, ψ̇
};
using FlightMeasurement = FlightMeasurementOf<double>;

/// The reference at a sample, on scalar `S` (`double` in the closed loop).
template <class S>
struct FlightReferenceOf {
  std::array<S, 3> position_m{};
  std::array<S, 3> velocity_m_s{};
  std::array<S, 3> accel_m_s2{};
  S yaw_rad = S(0.0);  ///< ψ^d
};
using FlightReference = FlightReferenceOf<double>;

/// The command and everything the controller computed on the way, on scalar `S`.
template <class S>
struct FlightCommandOf {
  Wrench<S> wrench{};                ///< commanded thrust F = m·u1 and torques
  std::array<S, 3> virtual_accel{};  ///< τ1, τ2, τ3 [m/s²]
  S thrust_accel = S(0.0);           ///< u1 [m/s²]
  std::array<S, 3> target_angle_rad{};
  std::array<AxisCommandOf<S>, 3> axis{};
};
using FlightCommand = FlightCommandOf<double>;

struct FlightControllerParams {
  PositionGains position{};
  double nominal_mass_kg = 0.5;  ///< m used for F = m·u1 [kg]
  double gravity_m_s2 = 9.81;    ///< g used by the controller [m/s²]
  TargetAngleForm target_angle_form = TargetAngleForm::kExact;
  /// Throws InvalidInput for invalid position gains, mass or gravity.
  void validate() const;
};

/// The controller of Figure 1 on scalar `S`.
template <class S>
class FlightControllerOf {
 public:
  /// Throws InvalidInput for invalid position gains, mass or gravity.
  FlightControllerOf(const FlightControllerParams& params, AttitudeControllerOf<S> attitude)
      : params_(params), attitude_(std::move(attitude)) {
    params_.validate();
  }
  /// The attitude controller back to its initial state (ESO z = 0, no previous target).
  void reset() { attitude_.reset(); }
  /// One sample: (9), (10) and the z law give τ, (11)-(12) the target angles and u1, the
  /// attitude controller the torques; the thrust command is F = m·u1 (nominal m).
  FlightCommandOf<S> step(const FlightMeasurementOf<S>& m, const FlightReferenceOf<double>& r) {
    FlightCommandOf<S> c;
    for (int i = 0; i < 3; ++i) {
      const S e1 = m.position_m[i] - r.position_m[i];
      const S e2 = m.velocity_m_s[i] - r.velocity_m_s[i];
      c.virtual_accel[i] = position_virtual_control(params_.position.axis[i], e1, e2,
                                                    r.accel_m_s2[i]);  // (9),(10)
    }
    const S yaw_ref = S(r.yaw_rad);
    const auto target =
        target_attitude(c.virtual_accel[0], c.virtual_accel[1], c.virtual_accel[2], yaw_ref,
                        params_.gravity_m_s2, params_.target_angle_form);  // (11),(12)
    c.thrust_accel = target.thrust_accel;
    c.target_angle_rad = {target.roll_rad, target.pitch_rad, yaw_ref};
    std::array<AxisMeasurementOf<S>, 3> am{};
    for (int i = 0; i < 3; ++i) {
      am[i] = {c.target_angle_rad[i], m.angle_rad[i], m.rate_rad_s[i]};
    }
    c.axis = attitude_.step(am);
    c.wrench.thrust_N = params_.nominal_mass_kg * c.thrust_accel;
    for (int i = 0; i < 3; ++i) c.wrench.torque_Nm[i] = c.axis[i].torque_Nm;
    return c;
  }
  const FlightControllerParams& params() const { return params_; }
  const AttitudeControllerOf<S>& attitude() const { return attitude_; }
  /// The attitude controller, to restore its state (reach/sampled_loop.h).
  AttitudeControllerOf<S>& attitude() { return attitude_; }

 private:
  FlightControllerParams params_;
  AttitudeControllerOf<S> attitude_;
};
using FlightController = FlightControllerOf<double>;

}  // namespace qc
