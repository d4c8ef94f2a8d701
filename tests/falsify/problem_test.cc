// SPDX-License-Identifier: MIT
#include "quadcert/falsify/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadcert/core/error.h"

namespace qc {
namespace {

/// The inner loop's ESO error under constant ω = W from e = 0, in fal's linear region: the
/// discrete error map of proofs/worst_case.md part A has the fixed point e1 = -W/β2',
/// e2 = -W·(β1/β2' - T/2), β2' = β2·δ1^(α-1).
FalsifyProblem eso_problem(int component) {
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kPeakEsoError;
  p.disturbance.bound = 1000.0;
  p.disturbance.pieces = 4;
  p.inner.horizon_s = 0.4;
  p.inner.settle_s = 0.1;
  p.inner.eso_error_component = component;
  p.validate();
  return p;
}

TEST(FalsifyProblemTest, ObjectiveMustFitTheSystem) {
  FalsifyProblem p;
  p.objective = FalsifyObjective::kM1;
  EXPECT_THROW(p.validate(), InvalidInput);
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kPeakPositionError;
  EXPECT_THROW(p.validate(), InvalidInput);
  EXPECT_THROW(parse_falsify_axis(FalsifySystem::kErrorSystem, "roll"), InvalidInput);
  EXPECT_THROW(parse_falsify_system("closed"), InvalidInput);
  EXPECT_THROW(parse_falsify_objective("peak"), InvalidInput);
}

TEST(FalsifyProblemTest, SamplesPerEvaluationAndParametersAreBounded) {
  FalsifyProblem p;       // the x error system over 20 s
  p.error.step_s = 1e-9;  // 2e10 RK4 steps per evaluation: minutes each
  try {
    p.validate();
    FAIL() << "step_s = 1e-9 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("step_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("samples per evaluation"), std::string::npos) << e.what();
  }
  p.error.step_s = 20.0 / kMaxFalsifySamples;
  EXPECT_NO_THROW(p.validate());
  FalsifyProblem inner;
  inner.system = FalsifySystem::kInnerLoop;
  inner.objective = FalsifyObjective::kM1;
  inner.inner.sample_period_s = 1e-7;  // 2e7 samples over 2 s
  EXPECT_THROW(inner.validate(), InvalidInput);
  // Six closed-loop channels of 10000 pieces each: 60000 parameters.
  FalsifyProblem closed;
  closed.system = FalsifySystem::kClosedLoop;
  closed.objective = FalsifyObjective::kSpec;
  closed.closed.scenario.duration_s = 10.0;
  closed.closed.channels =
      parse_closed_loop_channels("force.x,force.y,force.z,torque.roll,torque.pitch,torque.yaw");
  closed.disturbance.pieces = kMaxDisturbancePieces;
  EXPECT_THROW(closed.validate(), InvalidInput);
}

TEST(FalsifyProblemTest, ConstantOmegaGivesTheSteadyEsoErrorsOfTheDiscreteErrorMap) {
  for (int c : {1, 2}) {
    const FalsifyProblem p = eso_problem(c);
    const EsoGains& g = p.inner.params.eso;
    const double beta2_lin = g.beta2 * std::pow(g.delta1, g.alpha - 1.0);
    const double W = p.disturbance.bound;
    const double expected =
        c == 1 ? W / beta2_lin : W * (g.beta1 / beta2_lin - 0.5 * p.inner.sample_period_s);
    const Evaluation ev = evaluate(p, std::vector<double>(4, W));
    EXPECT_NEAR(ev.value, expected, 1e-9 * expected) << c;
  }
}

TEST(FalsifyProblemTest, V1dotIsNegativeWithoutDisturbanceAndPositiveUnderOne) {
  FalsifyProblem p;
  p.objective = FalsifyObjective::kV1dot;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = 2;
  p.error.horizon_s = 10.0;
  p.error.e1_0 = 0.5;
  p.error.radius = 0.01;
  p.validate();
  // d = 0: Theorem 1's V1' < 0 away from the origin.
  EXPECT_LT(evaluate(p, {0.0, 0.0}).value, 0.0);
  // d = D from rest: V1' = ∇V1·(x̃2, a + D) starts at +(∇V1)_2·D > 0 once the state moves,
  // and the state settles at tan(D/m)/k = 0.18 m, beyond the radius.
  p.error.e1_0 = 0.0;
  EXPECT_GT(evaluate(p, {2.0, 2.0}).value, 0.0);
}

TEST(FalsifyProblemTest, M1ReportsTheAlpha1ThatCondition23Needs) {
  FalsifyProblem p = eso_problem(1);
  p.objective = FalsifyObjective::kM1;
  p.validate();
  const Evaluation ev = evaluate(p, std::vector<double>(4, 1000.0));
  double alpha1_min = -1.0;
  for (const auto& [k, v] : ev.extras)
    if (k == "alpha1_min_23") alpha1_min = v;
  // M1 = max |v' + β1 e1| with v = 0 and steady e1 = W/β2': M1 = β1·W/β2' (after settle).
  const EsoGains& g = p.inner.params.eso;
  const double m1 = g.beta1 * 1000.0 / (g.beta2 * std::pow(g.delta1, g.alpha - 1.0));
  EXPECT_NEAR(ev.value, m1, 1e-9 * m1);
  const NlsefGains& n = p.inner.params.nlsef;
  EXPECT_NEAR(alpha1_min, m1 / std::sqrt(p.inner.zeta0), 1e-9 * alpha1_min);  // fal = sqrt above δ2
  (void)n;
}

TEST(FalsifyProblemTest, ResponseHasOneRowPerSample) {
  const FalsifyProblem p = eso_problem(2);
  const auto rows = response(p, std::vector<double>(4, 0.0));
  EXPECT_EQ(rows.size(), std::size_t(std::lround(0.4 / 1e-3) + 1));
}

}  // namespace
}  // namespace qc
