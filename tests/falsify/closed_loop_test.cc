// SPDX-License-Identifier: MIT
// The closed-loop system of quadcert falsify: the added series is exactly a force/torque on top
// of the scenario's, the position law's equilibrium under a constant force, the spec's
// robustness, the parsers' errors.
#include "quadcert/falsify/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/falsify/problem.h"
#include "quadcert/falsify/search.h"
#include "quadcert/model/plant.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {
namespace {

/// A hover at (0, 0, 5) from rest at the reference, yaw 0: the position error system starts at
/// the origin, so only the added disturbance moves it.
void set_hover(ClosedLoopSetup& s, double duration_s) {
  s.duration_s = duration_s;
  s.reference.x_amplitude_m = 0.0;
  s.reference.y_amplitude_m = 0.0;
  s.reference.angular_rate_rad_s = 0.0;
  s.reference.yaw_mode = YawMode::kConstant;
  s.initial.position_m = {0.0, 0.0, 5.0};
}

void expect_same_runs(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    for (std::size_t i = 0; i < a.log[k].state.size(); ++i)
      ASSERT_EQ(a.log[k].state[i], b.log[k].state[i]) << "sample " << k << " state " << i;
  }
  auto ma = run_metrics(a), mb = run_metrics(b);
  for (const auto& x : axis_run_metrics(a)) ma.push_back(x);
  for (const auto& x : axis_run_metrics(b)) mb.push_back(x);
  for (std::size_t i = 0; i < ma.size(); ++i) {
    if (std::isnan(ma[i].second)) {
      EXPECT_TRUE(std::isnan(mb[i].second)) << ma[i].first;
    } else {
      EXPECT_EQ(ma[i].second, mb[i].second) << ma[i].first;
    }
  }
}

TEST(ClosedLoopFalsifyTest, ZeroDisturbanceReproducesThePlainSimulateBitForBit) {
  ClosedLoopFalsifySetup s;
  s.scenario.duration_s = 1.0;
  s.channels = {0, 4};  // force.x, torque.pitch
  DisturbanceClass c;
  c.pieces = 3;
  c.horizon_s = s.scenario.duration_s;
  const ClosedLoopFalsifyRun run = run_closed_loop(s, c, std::vector<double>(6, 0.0), true);
  const SimulationResult plain = simulate(s.scenario);
  expect_same_runs(run.result, plain);
}

TEST(ClosedLoopFalsifyTest, AddedConstantForceEqualsTheScenarioConstantForceBitForBit) {
  // x + 0 = x exactly, so the added series and the scenario's own constant force are the same
  // input to the plant.
  const std::array<double, 3> force_N{0.1, -0.05, 0.0}, torque_Nm{0.0, 0.0, 0.002};
  ClosedLoopSetup plain;
  set_hover(plain, 1.0);
  ClosedLoopSetup own = plain;
  own.disturbance.force.constant_N = force_N;
  own.disturbance.torque.constant_Nm = torque_Nm;
  DisturbanceSeries series;
  series.force_N.assign(1000, force_N);
  series.torque_Nm.assign(1000, torque_Nm);
  SimulationOptions o;
  o.added_disturbance = &series;
  const SimulationResult a = simulate(own);
  const SimulationResult b = simulate(plain, o);
  expect_same_runs(a, b);
}

TEST(ClosedLoopFalsifyTest, ConstantForceShiftsTheHoverToThePositionLawEquilibrium) {
  // Constant earth-frame force F on x: acceleration d = F/mass on the error system (7)-(9),
  // whose equilibrium is m·atan(k·x~1) = d, x~1 = tan(d/m)/k (proofs/worst_case.md B), with the
  // slow pole near -0.27 /s: after 30 s (8 time constants) the offset is within 0.1 %.
  ClosedLoopFalsifySetup s;
  set_hover(s.scenario, 30.0);
  s.scenario.output.decimation = 1000;
  DisturbanceClass c;
  c.pieces = 1;
  c.horizon_s = s.scenario.duration_s;
  const double force_N = 0.25;
  const ClosedLoopFalsifyRun run = run_closed_loop(s, c, {force_N}, true);
  ASSERT_FALSE(run.result.diverged);
  const auto& g = s.scenario.position.axis[0];
  const double expected = std::tan(force_N / s.scenario.vehicle.mass_kg / g.m) / g.k;
  const SampleRecord& last = run.result.log.back();
  EXPECT_NEAR(last.state[kX] - last.ref_position_m[0], expected, 1e-3 * expected);
  EXPECT_NEAR(last.state[kY], 0.0, 1e-6);  // nothing pushes y
}

TEST(ClosedLoopFalsifyTest, SpecValueIsMinusRobustnessAndPositiveOnlyWhenViolated) {
  FalsifyProblem p;
  p.system = FalsifySystem::kClosedLoop;
  p.objective = FalsifyObjective::kSpec;
  set_hover(p.closed.scenario, 1.0);
  p.disturbance.pieces = 1;
  p.closed.spec = parse_threshold_spec("max_tilt_deg<=30");
  p.validate();
  EXPECT_EQ(p.disturbance.horizon_s, 1.0);
  // Hover without disturbance: tilt stays ~0, robustness ~30 deg, value ~ -30.
  const Evaluation calm = evaluate(p, {0.0});
  EXPECT_NEAR(calm.value, -30.0, 1e-6);
  EXPECT_LT(calm.value, p.claim_threshold());
  // >= flips the sign: tilt >= 30 is violated by the same run, by 30 deg.
  p.closed.spec = parse_threshold_spec("max_tilt_deg>=30");
  EXPECT_NEAR(evaluate(p, {0.0}).value, 30.0, 1e-6);
}

TEST(ClosedLoopFalsifyTest, EveryMethodSearchesTheVariablesAloneWithoutChannels) {
  // channels=none: the box is the search variables only (3 entries, no class block); every
  // method, multistart included, must search that box.
  FalsifyProblem p;
  p.system = FalsifySystem::kClosedLoop;
  p.objective = FalsifyObjective::kSpec;
  set_hover(p.closed.scenario, 0.2);
  p.closed.channels = parse_closed_loop_channels("none");
  for (const char* v : {"initial.roll", "initial.pitch", "initial.x"})
    p.closed.variables.push_back(parse_search_variable(v, "-0.1,0.1", std::string("search.") + v));
  p.closed.spec = parse_threshold_spec("max_tilt_deg<=20");
  p.validate();
  ASSERT_EQ(p.lower().size(), 3u);
  SearchOptions o;
  o.budget = 3;
  o.multistart_starts = 2;
  for (FalsifyMethod m : all_falsify_methods()) {
    if (!method_applies(m, p)) continue;  // ipopt does not transcribe the closed loop
    SCOPED_TRACE(to_string(m));
    const MethodResult r = run_method(p, m, o);
    EXPECT_TRUE(r.error.empty()) << r.error;
    ASSERT_TRUE(r.produced_value) << r.optimizer_status;
    EXPECT_EQ(r.best_parameters.size(), 3u);
  }
}

TEST(ClosedLoopFalsifyTest, ParameterVectorIsOneClassBlockPerChannelThenTheVariables) {
  ClosedLoopFalsifySetup s;
  s.channels = parse_closed_loop_channels("force.x,torque.roll");
  EXPECT_EQ(s.channels, (std::vector<int>{0, 3}));
  s.variables.push_back(parse_search_variable("initial.x", "-0.5,0.5", "search.initial.x"));
  DisturbanceClass c;
  c.pieces = 2;
  const auto lo = closed_loop_lower(s, c), hi = closed_loop_upper(s, c);
  const auto names = closed_loop_parameter_names(s, c);
  ASSERT_EQ(lo.size(), 5u);
  EXPECT_EQ(names[2], "torque.roll.d[0]");
  EXPECT_EQ(names[4], "search.initial.x");
  EXPECT_EQ(lo[4], -0.5);
  EXPECT_EQ(hi[4], 0.5);
}

TEST(ClosedLoopFalsifyTest, InitialOffsetVariableMovesTheStartBySoMuch) {
  ClosedLoopFalsifySetup s;
  set_hover(s.scenario, 0.01);
  s.channels = {};
  s.variables = {parse_search_variable("initial.x", "-0.5,0.5", "k"),
                 parse_search_variable("gust.amplitude.y", "0,1", "k")};
  DisturbanceClass c;
  const ClosedLoopFalsifyRun run = run_closed_loop(s, c, {0.25, 0.75}, true);
  EXPECT_EQ(run.scenario.initial.position_m[0], 0.25);
  EXPECT_EQ(run.scenario.disturbance.force.gust_amplitude_N[1], 0.75);
  EXPECT_EQ(run.result.log.front().state[kX], 0.25);
  EXPECT_THROW(run_closed_loop(s, c, {0.6, 0.0}, false), InvalidInput);  // outside the box
}

TEST(ClosedLoopFalsifyTest, BadWordsAreRejectedWithTheirName) {
  const auto message = [](auto f) {
    try {
      f();
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] { parse_closed_loop_channels("force.w"); }).find("force.w"),
            std::string::npos);
  EXPECT_NE(message([] { parse_closed_loop_channels("force.x,force.x"); }).find("twice"),
            std::string::npos);
  EXPECT_NE(message([] { parse_threshold_spec("tilt<=30"); }).find("unknown metric 'tilt'"),
            std::string::npos);
  EXPECT_NE(message([] { parse_threshold_spec("max_tilt_deg=30"); }).find("METRIC<=BOUND"),
            std::string::npos);
  EXPECT_NE(message([] { parse_threshold_spec("max_tilt_deg<=abc"); }).find("abc"),
            std::string::npos);
  EXPECT_NE(message([] { parse_search_variable("initial.x", "0.5,-0.5", "k"); }).find("inverted"),
            std::string::npos);
  EXPECT_NE(message([] { parse_search_variable("initial.x", "0.5,0.5", "k"); }).find("empty"),
            std::string::npos);
  EXPECT_NE(message([] { parse_search_variable("gust.duration_s", "0,1", "k"); }).find("> 0"),
            std::string::npos);
  EXPECT_NE(message([] { parse_search_variable("mass", "0,1", "k"); }).find("unknown"),
            std::string::npos);
}

}  // namespace
}  // namespace qc
