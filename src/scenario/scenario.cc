// SPDX-License-Identifier: MIT
#include "quadcert/scenario/scenario.h"

#include <algorithm>
#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

void Scenario::validate() const {
  require(!name.empty(), "scenario.name", "\"\"", "a non-empty string");
  ClosedLoopSetup::validate();
}

Scenario paper_sim_scenario() { return Scenario{}; }

Scenario paper_experiment_scenario() {
  Scenario s;
  static_cast<ClosedLoopSetup&>(s) = paper_experiment_setup();
  s.name = "paper-experiment";
  s.description = "Paper section 5.2: circle of radius 3 m about (5, 5) at 2 m, yaw 0, T = 2 ms";
  return s;
}

}  // namespace qc
