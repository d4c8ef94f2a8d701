// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/subsystems.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/loops/inner_loop_lyapunov.h"

namespace qc {
namespace {

const PositionAxisGains kTable1X{5.0, 0.5, 2.3, 7.5};

/// V = x̃1², NOT a Lyapunov function of the error system: V' = 2 x̃1 x̃2 > 0 whenever x̃1 and
/// x̃2 have the same sign.
struct SquareCandidate {
  CandidateValue operator()(const ErrorPoint& p) const {
    const double dot = 2.0 * p.e1 * p.e2;
    return {p.e1 * p.e1, dot, dot};
  }
};

ErrorSystemRun short_run(double e1, double e2) {
  ErrorSystemRun r;
  r.gains = kTable1X;
  r.e1_0 = e1;
  r.e2_0 = e2;
  r.horizon_s = 2.0;
  return r;
}

// The checker's V1 (V1Candidate, which reuses the RK4 stage's arctangents) is the V1 of
// loops/position_lyapunov.h, and its V' along the system is ∇V1·(x̃2, x̃2'), on a grid that
// spans the saturated and the linear regions.
TEST(SubsystemsTest, V1CandidateIsPositionV1) {
  const V1Candidate cand{kTable1X};
  for (double e1 : {-20.0, -1.0, -1e-3, 0.0, 2e-4, 0.3, 7.0}) {
    for (double e2 : {-5.0, -0.2, 0.0, 1e-5, 0.8, 12.0}) {
      const double as = std::atan(sliding_argument(kTable1X, e1, e2));
      const double aw = std::atan(velocity_argument(kTable1X, e2));
      const double a = position_error_accel(kTable1X, e1, e2);
      const CandidateValue cv = cand(ErrorPoint{e1, e2, as, aw, a});
      const double v = position_v1(kTable1X, e1, e2);
      EXPECT_NEAR(cv.v, v, 1e-14 * std::abs(v)) << e1 << " " << e2;
      const double dot = position_v1_dot_along(kTable1X, e1, e2, a);
      EXPECT_NEAR(cv.dot_along, dot, 1e-13 * (std::abs(dot) + 1e-300)) << e1 << " " << e2;
      const double closed = position_v1_dot_closed_form(kTable1X, e1, e2);
      EXPECT_NEAR(cv.closed, closed, 1e-13 * (std::abs(closed) + 1e-300)) << e1 << " " << e2;
    }
  }
}

TEST(SubsystemsTest, Theorem1HoldsOnTheIdealErrorSystem) {
  const ErrorSystemRun r = short_run(1.5, -0.8);
  const ErrorSystemStats st = run_error_system(r, V1Candidate{r.gains});
  EXPECT_EQ(st.samples, 2001);
  EXPECT_FALSE(st.vdot_nonneg_norm.has());
  EXPECT_LT(st.vdot_max.key, 0.0);
  EXPECT_LT(st.v_nonpositive.key, 0.0);  // -V < 0: V > 0
}

TEST(SubsystemsTest, NonLyapunovCandidateIsCaughtWithARealCounterexample) {
  // Start at (1, 1): V' = 2 at t = 0 already.
  const ErrorSystemRun r = short_run(1.0, 1.0);
  const ErrorSystemStats st = run_error_system(r, SquareCandidate{});
  ASSERT_TRUE(st.vdot_max.has());
  EXPECT_GT(st.vdot_max.key, 0.0);
  // Re-evaluate V' = 2 x̃1 x̃2 at the reported state, independently of the checker.
  const auto& x = st.vdot_max.at.x;
  EXPECT_GT(2.0 * x[0] * x[1], 0.0);
  EXPECT_DOUBLE_EQ(2.0 * x[0] * x[1], st.vdot_max.at.value);
}

TEST(SubsystemsTest, PerturbedErrorSystemMakesV1DotPositive) {
  // x̃2' = τ - ẍ^d + d with d = 1 m/s²: the equilibrium moves to x̃2 = 0, atan(k x̃1) = d/m,
  // where V1' = ∇V1·(0, 0) = 0 but the trajectory passes states with V1' > 0 (V1 has its
  // minimum at the origin, not at the new equilibrium, so V1 must increase on the way).
  ErrorSystemRun r = short_run(0.0, 0.0);
  r.accel_perturbation = 1.0;
  r.horizon_s = 5.0;
  const ErrorSystemStats st = run_error_system(r, V1Candidate{r.gains});
  ASSERT_TRUE(st.vdot_max.has());
  EXPECT_GT(st.vdot_max.key, 0.0);
  const auto& x = st.vdot_max.at.x;
  const double vdot =
      position_v1_dot_along(r.gains, x[0], x[1], position_error_accel(r.gains, x[0], x[1]) + 1.0);
  EXPECT_GT(vdot, 0.0);
  EXPECT_NEAR(vdot, st.vdot_max.at.value, 1e-12);
}

TEST(SubsystemsTest, ClosedFormAgreesWithDifferencedV1WithinTruncationError) {
  // Central difference at h = 1 ms: relative error ~ (h·L)²/6 with L ≈ 42 → ~3e-4.
  const ErrorSystemRun r = short_run(-2.0, 2.0);
  const ErrorSystemStats st = run_error_system(r, V1Candidate{r.gains});
  EXPECT_LT(st.disagreement.key / st.max_abs_closed, 1e-3);
  EXPECT_GT(st.disagreement.key, 0.0);  // differencing is not exact: the check can fail
}

TEST(SubsystemsTest, LockstepLanesGiveTheSingleTrajectoryResults) {
  // Lanes are independent trajectories: each lane's findings equal those of the same run on
  // its own, bit for bit (the checker's results do not depend on the block layout).
  ErrorSystemRun runs[kErrorSystemLanes];
  for (int i = 0; i < kErrorSystemLanes; ++i) {
    runs[i] = short_run(-2.0 + 0.3 * i, 1.5 - 0.2 * i);
    runs[i].horizon_s = 0.5;
    runs[i].trajectory = 10 + i;
  }
  ErrorSystemStats out[kErrorSystemLanes];
  run_error_system_lanes<kErrorSystemLanes>(runs, V1Candidate{kTable1X}, out);
  for (int i = 0; i < kErrorSystemLanes; ++i) {
    const ErrorSystemStats one = run_error_system(runs[i], V1Candidate{kTable1X});
    EXPECT_EQ(out[i].samples, one.samples);
    EXPECT_EQ(out[i].samples_away, one.samples_away);
    EXPECT_EQ(out[i].vdot_max.key, one.vdot_max.key);
    EXPECT_EQ(out[i].vdot_max.at.x[0], one.vdot_max.at.x[0]);
    EXPECT_EQ(out[i].vdot_max.trajectory, 10 + i);
    EXPECT_EQ(out[i].v_nonpositive.key, one.v_nonpositive.key);
    EXPECT_EQ(out[i].disagreement.key, one.disagreement.key);
    EXPECT_EQ(out[i].disagreement.at.t_s, one.disagreement.at.t_s);
    EXPECT_EQ(out[i].max_abs_closed, one.max_abs_closed);
  }
}

TEST(SubsystemsTest, OmegaSignalIntegratesConsistently) {
  OmegaSignal s{2.0, {3.0, 1.0}, {0.5, 2.0}, {0.3, -1.0}};
  const double t = 0.77, h = 1e-5;
  EXPECT_NEAR((s.f(t + h) - s.f(t - h)) / (2 * h), s.omega(t), 1e-6);
  EXPECT_NEAR((s.f_integral(t + h) - s.f_integral(t - h)) / (2 * h), s.f(t), 1e-6);
  EXPECT_DOUBLE_EQ(s.f(0.0), 2.0);
  EXPECT_DOUBLE_EQ(s.f_integral(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.bound(), 4.0);
}

TEST(SubsystemsTest, InnerLoopTracksAndEsoConvergesForConstantDisturbance) {
  // ω = 0 (f constant), v constant: the ESO error system (18)-(19) is GAS
  // (proofs/eso_condition.md), so e1, e2 → 0 and ζ → 0, s1 → 0.
  InnerLoopRun r;
  r.params = table2_adrc_params()[kRoll];
  r.b_true = r.params.eso.b0;
  r.disturbance.f0 = 10.0;
  r.v_amplitude = 0.0;
  r.x1_0 = 0.5;
  r.horizon_s = 3.0;
  r.settle_s = 2.0;
  std::vector<InnerSeriesRow> rows;
  const InnerLoopStats st = run_inner_loop(r, &rows);
  EXPECT_TRUE(st.finite);
  EXPECT_LT(st.e1_max.key, 1e-6);
  EXPECT_LT(st.e2_max.key, 1e-3);
  EXPECT_LT(std::abs(rows.back().zeta), 1e-3);
  EXPECT_LT(std::abs(rows.back().x1), 1e-3);
}

TEST(SubsystemsTest, TinyAlpha1LeavesLargeZeta0) {
  // α1 = 0.1: ζ0* = (M1/α1)² grows by (15/0.1)² = 22500 against Table 2.
  InnerLoopRun r;
  r.params = table2_adrc_params()[kRoll];
  r.b_true = r.params.eso.b0;
  r.disturbance = OmegaSignal{0.0, {50.0}, {1.0}, {0.0}};
  r.v_amplitude = 0.5;
  r.horizon_s = 2.0;
  const InnerLoopStats nominal = run_inner_loop(r);
  r.params.nlsef.alpha1 = 0.1;
  const InnerLoopStats tiny = run_inner_loop(r);
  EXPECT_GT(tiny.alpha1_min_23, 0.1);  // (23) violated for ζ0 = 0.05
  EXPECT_GT(tiny.zeta0_star, nominal.zeta0_star);
}

}  // namespace
}  // namespace qc
