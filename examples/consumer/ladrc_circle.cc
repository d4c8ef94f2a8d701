// SPDX-License-Identifier: MIT
// A user's own attitude controller in quadcert's analyses, through the library's extension
// point (quadcert/control/user_attitude.h): the linear ADRC of linear_adrc.h in place of the
// paper's ADRC, in
//   1. qc::simulate on the scenario (default paper-sim), beside the built-in ADRC;
//   2. a closed-loop falsify search (falsify/search.h): a roll torque |d| <= 0.01 N·m in two
//      pieces on a 1 s hover, requirement max_tilt_deg <= 1;
//   3. gain-region's performance condition (certify/performance.h) over the controller
//      bandwidth ω_c in [10, 40] rad/s (4 samples), rms position error after 10 s <= 5 mm.
//
//   ladrc_circle [SCENARIO]
//
// Exit status: 0 the linear ADRC's run did not diverge; 1 it did; 2 bad input (the library's
// InvalidInput message is printed).
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>

#include "linear_adrc.h"
#include "quadcert/certify/gain_region.h"
#include "quadcert/certify/performance.h"
#include "quadcert/core/error.h"
#include "quadcert/core/verdict.h"
#include "quadcert/falsify/problem.h"
#include "quadcert/falsify/search.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/closed_loop.h"

namespace {

void print_run(const char* label, const qc::SimulationResult& r) {
  std::printf(
      "%-12s diverged %-3s  max position error after 3 s %.6g m  rms after 10 s %.6g m"
      "  max tilt %.6g deg\n",
      label, r.diverged ? "yes" : "no", r.metrics.max_position_error_after_3s_m,
      r.metrics.rms_position_error_after_10s_m, r.metrics.max_tilt_deg);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "paper-sim";
  try {
    const qc::Scenario scenario = qc::load_scenario(name, {});
    // 1. The same scenario with the built-in ADRC and with the user's controller.
    qc::Scenario user = scenario;
    qc::set_user_controller(user, example::linear_adrc_factory());
    const qc::SimulationResult builtin_run = qc::simulate(scenario);
    const qc::SimulationResult user_run = qc::simulate(user);
    std::printf("%s over %g s, T = %g s\n", scenario.name.c_str(), scenario.duration_s,
                scenario.sample_period_s);
    print_run(qc::to_string(scenario.controller).c_str(), builtin_run);
    print_run(user.user_controller.name().c_str(), user_run);

    // 2. Closed-loop falsify with the user's controller: a hover of 1 s under a roll torque.
    qc::FalsifyProblem p;
    p.system = qc::FalsifySystem::kClosedLoop;
    p.objective = qc::FalsifyObjective::kSpec;
    p.closed.scenario = user;
    p.closed.scenario.duration_s = 1.0;
    p.closed.scenario.reference.x_amplitude_m = 0.0;
    p.closed.scenario.reference.y_amplitude_m = 0.0;
    p.closed.scenario.reference.yaw_mode = qc::YawMode::kConstant;
    p.closed.scenario.initial.position_m = {p.closed.scenario.reference.x_center_m,
                                            p.closed.scenario.reference.y_center_m,
                                            p.closed.scenario.reference.z_m};
    p.closed.channels = qc::parse_closed_loop_channels("torque.roll");
    p.closed.spec = qc::parse_threshold_spec("max_tilt_deg<=1");
    p.disturbance.bound = 0.01;
    p.disturbance.pieces = 2;
    p.validate();
    qc::SearchOptions so;
    so.budget = 32;
    so.seed = 1;
    const qc::FalsifyResult f = qc::run_falsify(p, {qc::FalsifyMethod::kCmaes}, so);
    std::printf("falsify %s: %s (%s), best -rho = %.6g deg after %ld simulations\n",
                p.closed.spec.text().c_str(), qc::search_verdict_word(f.verdict),
                qc::to_string(f.verdict), f.methods[0].best_value, f.methods[0].evaluations);

    // 3. The performance condition over the user's own gain, passed to its factory.
    const qc::UserControllerAtGains at = [](const std::map<std::string, double>& gains, double T) {
      auto g = example::default_linear_adrc_gains();
      for (auto& a : g) a.controller_bandwidth_rad_s = gains.at("ladrc.omega_c");
      return std::make_unique<example::LinearAdrc>(g, T);
    };
    qc::GainRegionOptions o;
    o.conditions = {"performance"};
    o.parameters = {{"ladrc.omega_c", "rad/s", 10.0, 40.0}};
    o.settings.performance = qc::user_controller_performance(
        scenario, "linear-adrc", at, {"ladrc.omega_c"}, "rms_position_error_after_10s_m", 0.005);
    o.settings.performance.samples_per_axis = 4;
    const qc::GainRegionResult region = qc::run_gain_region(o);
    std::printf("performance rms_position_error_after_10s_m <= 0.005 over omega_c in [10, 40]:\n");
    for (const auto& leaf : region.regions[0].leaves) {
      std::printf("  omega_c in [%g, %g]: %s\n", leaf.box[0].lo(), leaf.box[0].hi(),
                  qc::to_string(leaf.decision.verdict));
    }
    return user_run.diverged ? 1 : 0;
  } catch (const qc::InvalidInput& e) {
    std::fprintf(stderr, "ladrc_circle: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ladrc_circle: %s\n", e.what());
    return 3;
  }
}
