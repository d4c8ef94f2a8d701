// SPDX-License-Identifier: MIT
#include "scenario/scenario.h"

#include <cmath>

#include "core/error.h"

namespace qc {

IntegratorMethod parse_integrator_method(const std::string& name) {
  if (name == "rk4") return IntegratorMethod::kRk4;
  if (name == "dopri5") return IntegratorMethod::kDopri5;
  throw InvalidInput("integrator.method = \"" + name + "\": must be one of \"rk4\", \"dopri5\"");
}

std::string to_string(IntegratorMethod method) {
  return method == IntegratorMethod::kRk4 ? "rk4" : "dopri5";
}

void IntegratorOptions::validate(const std::string& prefix) const {
  require(substeps >= 1 && substeps <= 1000, prefix + ".substeps", substeps, "in [1, 1000]");
  require_positive(prefix + ".abs_tol", abs_tol);
  require_positive(prefix + ".rel_tol", rel_tol);
}

void InitialState::validate(const std::string& prefix) const {
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    require_finite(prefix + ".position_m" + idx, position_m[i]);
    require_finite(prefix + ".velocity_m_s" + idx, velocity_m_s[i]);
    require_finite(prefix + ".angle_rad" + idx, angle_rad[i]);
    require_finite(prefix + ".rate_rad_s" + idx, rate_rad_s[i]);
  }
}

void DivergenceBounds::validate(const std::string& prefix) const {
  require_positive(prefix + ".max_position_error_m", max_position_error_m);
  require_positive(prefix + ".max_rate_rad_s", max_rate_rad_s);
  require_in_range(prefix + ".max_tilt_deg", max_tilt_deg, 1e-3, 180.0);
  require_positive(prefix + ".max_observer_rate_rad_s", max_observer_rate_rad_s);
  require_positive(prefix + ".max_observer_disturbance_rad_s2", max_observer_disturbance_rad_s2);
  require_positive(prefix + ".max_torque_command_Nm", max_torque_command_Nm);
}

void OutputOptions::validate(const std::string& prefix) const {
  require(decimation >= 1, prefix + ".decimation", decimation, ">= 1");
}

void Scenario::validate() const {
  require(!name.empty(), "scenario.name", "\"\"", "a non-empty string");
  require_positive("scenario.duration_s", duration_s);
  require(std::isfinite(sample_period_s) && sample_period_s > 0.0 && sample_period_s <= 0.1,
          "scenario.sample_period_s", sample_period_s, "in (0, 0.1]");
  require(duration_s / sample_period_s <= 1e8, "scenario.duration_s", duration_s,
          "at most 1e8 sample periods");
  vehicle.validate("vehicle");
  position.validate("position");
  for (int i = 0; i < 3; ++i) {
    adrc[i].validate(std::string("attitude.") + axis_name(i));
    pid[i].validate(std::string("pid.") + axis_name(i));
  }
  reference.validate("reference");
  initial.validate("initial");
  integrator.validate("integrator");
  disturbance.validate("disturbance");
  bounds.validate("bounds");
  output.validate("output");
}

Scenario paper_sim_scenario() { return Scenario{}; }

Scenario paper_experiment_scenario() {
  Scenario s;
  s.name = "paper-experiment";
  s.description = "Paper section 5.2: circle of radius 3 m about (5, 5) at 2 m, yaw 0, T = 2 ms";
  s.duration_s = 70.0;
  s.sample_period_s = 0.002;
  s.reference.x_center_m = 5.0;
  s.reference.x_amplitude_m = 3.0;
  s.reference.y_center_m = 5.0;
  s.reference.y_amplitude_m = 3.0;
  s.reference.z_m = 2.0;
  s.reference.angular_rate_rad_s = 0.1;
  s.reference.yaw_mode = YawMode::kConstant;
  s.reference.yaw_rad = 0.0;
  s.initial.position_m = {5.0, 8.0, 2.0};
  return s;
}

}  // namespace qc
