// SPDX-License-Identifier: MIT
// Checks a modified controller's ESO gains with quadcert's analyses: the ESO condition
// beta2 - 3/4 beta1^2 > 0 (certify/eso_conditions.h) at the gains, then a closed-loop
// simulation of the scenario with those gains (sim/closed_loop.h).
//
//   check_gains [SCENARIO] [KEY=VALUE]...
//   e.g. check_gains paper-sim attitude.roll.beta1=100 attitude.pitch.beta1=100
//                              attitude.yaw.beta1=100 attitude.yaw.beta2=29000
//
// Exit status: 0 the condition is certified and the run did not diverge; 1 otherwise; 2 bad
// input (the library's InvalidInput message is printed).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"
#include "quadcert/certify/eso_conditions.h"
#include "quadcert/core/error.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/closed_loop.h"

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "paper-sim";
  std::vector<std::string> overrides(argv + (argc > 1 ? 2 : 1), argv + argc);
  try {
    qc::Scenario scenario = qc::load_scenario(name, overrides);
    scenario.validate();

    // The ESO condition at the scenario's gains: the condition's inputs read from the scenario.
    const auto condition = qc::make_eso_condition_condition({"roll", "pitch", "yaw"});
    const auto numbers = qc::scenario_numbers(scenario);
    std::vector<double> point;
    for (const auto& input : condition->inputs()) point.push_back(numbers.at(input.key));
    const qc::Verdict eso = qc::point_verdict(*condition, point);
    std::printf("%s at the gains: %s\n", condition->name().c_str(), qc::to_string(eso));

    // A closed-loop run with the same gains.
    const qc::SimulationResult run = qc::simulate(scenario);
    std::printf("simulation of %s over %g s: %s\n", scenario.name.c_str(), scenario.duration_s,
                run.diverged ? "diverged" : "did not diverge");
    return eso == qc::Verdict::kCertified && !run.diverged ? 0 : 1;
  } catch (const qc::InvalidInput& e) {
    std::fprintf(stderr, "check_gains: %s\n", e.what());
    return 2;
  }
}
