// SPDX-License-Identifier: MIT
#include "control/attitude.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace qc {

const char* axis_name(int axis) {
  static const char* const kNames[3] = {"roll", "pitch", "yaw"};
  return kNames[axis];
}

void AdrcAxisParams::validate(const std::string& prefix) const {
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

void PidAxisParams::validate(const std::string& prefix) const {
  require_positive(prefix + ".angle_kp", angle.kp);
  require_non_negative(prefix + ".angle_td", angle.td);
  require_positive(prefix + ".rate_kp", rate_kp);
  require_non_negative(prefix + ".rate_ki", rate_ki);
  require_non_negative(prefix + ".rate_kd", rate_kd);
}

std::array<PidAxisParams, 3> default_pid_params(const VehicleParams& vehicle) {
  // For the rate plant I·ω' = M a proportional rate gain K gives a first-order loop with time
  // constant I/K and 10-90 % rise time ln(9)·I/K, so K = ln(9)·I/t_r with t_r the ADRC inner
  // loop's rise time. The integral gain puts the PI corner kPidIntegralCornerRatio below the
  // loop bandwidth K/I. No derivative term: a first-order plant does not need one.
  std::array<PidAxisParams, 3> p{};
  const auto adrc = table2_adrc_params();
  const double rise_time_s[3] = {kPidTargetRiseTimeRollS, kPidTargetRiseTimePitchS,
                                 kPidTargetRiseTimeYawS};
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

AdrcAxisController::AdrcAxisController(const AdrcAxisParams& params, double sample_period_s,
                                       bool wrap_angle)
    : params_(params),
      outer_(params.outer, sample_period_s, wrap_angle),
      eso_(params.eso, sample_period_s) {
  params_.validate("attitude");
}

void AdrcAxisController::reset() {
  outer_.reset();
  eso_.reset();
}

AxisCommand AdrcAxisController::step_rate(double rate_ref_rad_s, double measured_rate_rad_s) {
  AxisCommand c;
  c.rate_ref_rad_s = rate_ref_rad_s;
  c.z1 = eso_.z1();
  c.z2 = eso_.z2();
  c.torque_Nm = nlsef(params_.nlsef, params_.eso.b0, rate_ref_rad_s, c.z1, c.z2);  // (20)
  eso_.update(measured_rate_rad_s, c.torque_Nm);  // (16)-(17), input = commanded torque
  return c;
}

AxisCommand AdrcAxisController::step(const AxisMeasurement& m) {
  const double v = outer_.step(m.target_rad, m.angle_rad, m.rate_rad_s);  // (24)
  return step_rate(v, m.rate_rad_s);
}

PidAxisController::PidAxisController(const PidAxisParams& params, double sample_period_s,
                                     bool wrap_angle)
    : params_(params),
      sample_period_s_(sample_period_s),
      outer_(params.angle, sample_period_s, wrap_angle) {
  params_.validate("pid");
}

void PidAxisController::reset() {
  outer_.reset();
  integral_ = 0.0;
  previous_error_ = 0.0;
  has_previous_ = false;
}

AxisCommand PidAxisController::step_rate(double rate_ref_rad_s, double measured_rate_rad_s) {
  const double error = rate_ref_rad_s - measured_rate_rad_s;
  const double derivative = has_previous_ ? (error - previous_error_) / sample_period_s_ : 0.0;
  integral_ += error * sample_period_s_;
  previous_error_ = error;
  has_previous_ = true;
  AxisCommand c;
  c.rate_ref_rad_s = rate_ref_rad_s;
  c.z1 = std::numeric_limits<double>::quiet_NaN();
  c.z2 = std::numeric_limits<double>::quiet_NaN();
  c.torque_Nm =
      params_.rate_kp * error + params_.rate_ki * integral_ + params_.rate_kd * derivative;
  return c;
}

AxisCommand PidAxisController::step(const AxisMeasurement& m) {
  const double v = outer_.step(m.target_rad, m.angle_rad, m.rate_rad_s);
  return step_rate(v, m.rate_rad_s);
}

namespace {

template <class Axis, class Params>
class ThreeAxis final : public AttitudeController {
 public:
  ThreeAxis(const std::array<Params, 3>& p, double t, std::string name)
      : axes_{Axis(p[0], t, false), Axis(p[1], t, false), Axis(p[2], t, true)},
        name_(std::move(name)) {}
  void reset() override {
    for (auto& a : axes_) a.reset();
  }
  std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>& m) override {
    return {axes_[0].step(m[0]), axes_[1].step(m[1]), axes_[2].step(m[2])};
  }
  std::string name() const override { return name_; }

 private:
  std::array<Axis, 3> axes_;
  std::string name_;
};

}  // namespace

AttitudeControllerKind parse_attitude_controller_kind(const std::string& name) {
  if (name == "adrc") return AttitudeControllerKind::kAdrc;
  if (name == "pid") return AttitudeControllerKind::kPid;
  throw InvalidInput("attitude.controller = \"" + name + "\": must be one of \"adrc\", \"pid\"");
}

std::string to_string(AttitudeControllerKind kind) {
  return kind == AttitudeControllerKind::kAdrc ? "adrc" : "pid";
}

std::unique_ptr<AttitudeController> make_adrc_attitude(const std::array<AdrcAxisParams, 3>& p,
                                                       double sample_period_s) {
  return std::make_unique<ThreeAxis<AdrcAxisController, AdrcAxisParams>>(p, sample_period_s,
                                                                         "adrc");
}

std::unique_ptr<AttitudeController> make_pid_attitude(const std::array<PidAxisParams, 3>& p,
                                                      double sample_period_s) {
  return std::make_unique<ThreeAxis<PidAxisController, PidAxisParams>>(p, sample_period_s, "pid");
}

}  // namespace qc
