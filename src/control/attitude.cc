// SPDX-License-Identifier: MIT
#include "quadcert/control/attitude.h"

#include <cmath>

#include "quadcert/control/rate_step_response.h"
#include "quadcert/core/error.h"

namespace qc {

const char* axis_name(int axis) {
  static const char* const kNames[3] = {"roll", "pitch", "yaw"};
  return kNames[axis];
}

template <>
void AdrcAxisParamsOf<double>::validate(const std::string& prefix) const {
  eso.validate(prefix);
  nlsef.validate(prefix);
  outer.validate(prefix);
}

std::array<AdrcAxisParams, 3> table2_adrc_params() {
  std::array<AdrcAxisParams, 3> p{};
  // Table 2: γ1 = β1, γ2 = β2, b0, η1 = α1, p = kp, d = T_D.
  p[kRoll].eso.beta1 = 1.4e3;
  p[kRoll].eso.beta2 = 2.9e4;
  p[kRoll].nlsef.alpha1 = 15.0;
  p[kRoll].outer = {1.0, 0.1};
  p[kPitch].eso.beta1 = 1.4e3;
  p[kPitch].eso.beta2 = 3.0e4;
  p[kPitch].nlsef.alpha1 = 15.0;
  p[kPitch].outer = {1.0, 0.1};
  p[kYaw].eso.beta1 = 1.3e3;
  p[kYaw].eso.beta2 = 5.0e3;
  p[kYaw].nlsef.alpha1 = 3.0;
  p[kYaw].outer = {10.0, 0.1};
  for (auto& a : p) a.eso.b0 = 5.0e2;
  return p;
}

template <>
void PidAxisParamsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".angle_kp", angle.kp);
  require_non_negative(prefix + ".angle_td", angle.td);
  require_positive(prefix + ".rate_kp", rate_kp);
  require_non_negative(prefix + ".rate_ki", rate_ki);
  require_non_negative(prefix + ".rate_kd", rate_kd);
}

std::array<double, 3> adrc_rate_rise_times_s(const VehicleParams& vehicle) {
  std::array<double, 3> rise_time_s{};
  const auto adrc = table2_adrc_params();
  for (int i = 0; i < 3; ++i) {
    AdrcAxisController c(adrc[i], kPidTuningSamplePeriodS, i == kYaw);
    RateStepOptions o;
    o.inertia_kg_m2 = vehicle.inertia_kg_m2[i];
    o.sample_period_s = kPidTuningSamplePeriodS;
    rise_time_s[i] =
        rate_step_response([&c](double v, double w) { return c.step_rate(v, w).torque_Nm; }, o)
            .rise_time_s;
    if (!std::isfinite(rise_time_s[i])) {
      throw NumericalFailure(std::string("adrc_rate_rise_times_s: the ADRC ") + axis_name(i) +
                             " rate loop never reaches 90 % of the step");
    }
  }
  return rise_time_s;
}

std::array<PidAxisParams, 3> default_pid_params(const VehicleParams& vehicle) {
  // For the rate plant I·ω' = M a proportional rate gain K gives a first-order loop with time
  // constant I/K and 10-90 % rise time ln(9)·I/K, so K = ln(9)·I/t_r with t_r the ADRC inner
  // loop's rise time. The integral gain puts the PI corner kPidIntegralCornerRatio below the
  // loop bandwidth K/I. No derivative term: a first-order plant does not need one.
  std::array<PidAxisParams, 3> p{};
  const auto adrc = table2_adrc_params();
  const std::array<double, 3> rise_time_s = adrc_rate_rise_times_s(vehicle);
  for (int i = 0; i < 3; ++i) {
    const double inertia = vehicle.inertia_kg_m2[i];
    p[i].angle = adrc[i].outer;
    p[i].rate_kp = std::log(9.0) * inertia / rise_time_s[i];
    const double bandwidth_rad_s = p[i].rate_kp / inertia;
    p[i].rate_ki = p[i].rate_kp * bandwidth_rad_s / kPidIntegralCornerRatio;
    p[i].rate_kd = 0.0;
  }
  return p;
}

AttitudeControllerKind parse_attitude_controller_kind(const std::string& name) {
  if (name == "adrc") return AttitudeControllerKind::kAdrc;
  if (name == "pid") return AttitudeControllerKind::kPid;
  throw InvalidInput("attitude.controller = \"" + name + "\": must be one of \"adrc\", \"pid\"");
}

std::string to_string(AttitudeControllerKind kind) {
  switch (kind) {
    case AttitudeControllerKind::kAdrc:
      return "adrc";
    case AttitudeControllerKind::kPid:
      return "pid";
    case AttitudeControllerKind::kUser:
      return "user";
  }
  return "adrc";  // unreachable: every enumerator is handled above
}

AttitudeController make_adrc_attitude(const std::array<AdrcAxisParams, 3>& p,
                                      double sample_period_s) {
  return AttitudeController(AttitudeController::Adrc(p, sample_period_s));
}

AttitudeController make_pid_attitude(const std::array<PidAxisParams, 3>& p,
                                     double sample_period_s) {
  return AttitudeController(AttitudeController::Pid(p, sample_period_s));
}

}  // namespace qc
