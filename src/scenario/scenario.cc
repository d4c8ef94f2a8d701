// SPDX-License-Identifier: MIT
#include "scenario/scenario.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"

namespace qc {

void Scenario::validate() const {
  require(!name.empty(), "scenario.name", "\"\"", "a non-empty string");
  ClosedLoopSetup::validate();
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
