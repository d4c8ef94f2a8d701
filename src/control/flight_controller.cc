// SPDX-License-Identifier: MIT
#include "control/flight_controller.h"

#include "core/error.h"

namespace qc {

FlightController::FlightController(const FlightControllerParams& params,
                                   AttitudeController attitude)
    : params_(params), attitude_(std::move(attitude)) {
  params_.position.validate();
  require_positive("vehicle.mass_kg", params_.nominal_mass_kg);
  require_positive("vehicle.gravity_m_s2", params_.gravity_m_s2);
}

void FlightController::reset() { attitude_.reset(); }

FlightCommand FlightController::step(const FlightMeasurement& m, const FlightReference& r) {
  FlightCommand c;
  for (int i = 0; i < 3; ++i) {
    const double e1 = m.position_m[i] - r.position_m[i];
    const double e2 = m.velocity_m_s[i] - r.velocity_m_s[i];
    c.virtual_accel[i] =
        position_virtual_control(params_.position.axis[i], e1, e2, r.accel_m_s2[i]);  // (9),(10)
  }
  const auto target =
      target_attitude(c.virtual_accel[0], c.virtual_accel[1], c.virtual_accel[2], r.yaw_rad,
                      params_.gravity_m_s2, params_.target_angle_form);  // (11),(12)
  c.thrust_accel = target.thrust_accel;
  c.target_angle_rad = {target.roll_rad, target.pitch_rad, r.yaw_rad};
  std::array<AxisMeasurement, 3> am{};
  for (int i = 0; i < 3; ++i) {
    am[i] = {c.target_angle_rad[i], m.angle_rad[i], m.rate_rad_s[i]};
  }
  c.axis = attitude_.step(am);
  c.wrench.thrust_N = params_.nominal_mass_kg * c.thrust_accel;
  for (int i = 0; i < 3; ++i) c.wrench.torque_Nm[i] = c.axis[i].torque_Nm;
  return c;
}

}  // namespace qc
