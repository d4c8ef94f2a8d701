// SPDX-License-Identifier: MIT
#include "quadcert/control/outer_loop.h"

#include <gtest/gtest.h>

#include <random>
#include <type_traits>

#include "quadcert/core/scalar.h"
#include "scalar_test_util.h"

namespace qc {
namespace {

TEST(OuterLoopTest, FirstSampleHasZeroTargetRate) {
  OuterLoopPd pd({2.0, 0.1}, 1e-3, false);
  // ε = 0.3, ε' = 0 - 0.5 (ρ' = 0 at the first sample).
  EXPECT_NEAR(pd.step(0.3, 0.0, 0.5), 2.0 * (0.3 + 0.1 * (-0.5)), 1e-15);
}

TEST(OuterLoopTest, TargetRateIsTheBackwardDifference) {
  OuterLoopPd pd({1.0, 0.1}, 1e-3, false);
  pd.step(0.0, 0.0, 0.0);
  // ρ goes 0 -> 0.001 in one sample: ρ' = 1 rad/s.
  EXPECT_NEAR(pd.step(0.001, 0.0, 0.2), 0.001 + 0.1 * (1.0 - 0.2), 1e-12);
}

TEST(OuterLoopTest, YawErrorAndIncrementAreWrapped) {
  OuterLoopPd pd({1.0, 0.1}, 1e-3, true);
  pd.step(kPi - 0.001, 0.0, 0.0);
  // Target crosses +π to -π + 0.001: the increment is 0.002 rad, not -2π.
  const double v = pd.step(-kPi + 0.001, kPi - 0.002, 0.0);
  EXPECT_NEAR(v, 0.003 + 0.1 * 2.0, 1e-9);
}

TEST(OuterLoopTest, ResetForgetsThePreviousTarget) {
  OuterLoopPd pd({1.0, 0.1}, 1e-3, false);
  pd.step(1.0, 0.0, 0.0);
  pd.reset();
  EXPECT_NEAR(pd.step(0.0, 0.0, 0.0), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// The PD step (24): one template, run on double, AutoDiff and Interval.

template <class S>
class OuterLoopTypedTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, AutoDiff, Interval>;
TYPED_TEST_SUITE(OuterLoopTypedTest, Scalars);

TYPED_TEST(OuterLoopTypedTest, PointValuesAgreeWithTheDoubleInstantiation) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  const OuterLoopGains g{10.0, 0.1};
  for (double err : {-0.4, 0.0, 0.03}) {
    const double v = outer_loop_pd(g, err, 0.002, -0.5, 1e-3);
    const S vs = outer_loop_pd(g, Ops::make(err), Ops::make(0.002), Ops::make(-0.5), 1e-3);
    EXPECT_TRUE(Ops::encloses(vs, v)) << err;
  }
}

TYPED_TEST(OuterLoopTypedTest, StatefulLoopAgreesWithTheDoubleLoop) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  // Yaw wrapping shifts by a multiple of 2π chosen on the point value: an interval that has
  // widened by rounding has none, so intervals run the unwrapped (roll, pitch) loop.
  const bool wrap = !std::is_same_v<S, Interval>;
  OuterLoopPd pd({1.0, 0.1}, 1e-3, wrap);
  OuterLoopPdOf<S> ps(OuterLoopGains{1.0, 0.1}.cast<S>(), Ops::make(1e-3), wrap);
  for (int k = 0; k < 50; ++k) {
    const double target = kPi - 0.01 + 0.001 * k, angle = 0.02 * k, rate = 0.1;
    const double v = pd.step(target, angle, rate);
    const S vs = ps.step(Ops::make(target), Ops::make(angle), Ops::make(rate));
    ASSERT_TRUE(Ops::encloses(vs, v)) << k;
  }
}

// ∂v/∂ε = kp, ∂v/∂Δρ = kp·T_D/T, ∂v/∂rate = -kp·T_D; ∂v/∂kp = ε + T_D·ε', ∂v/∂T_D = kp·ε'.
TEST(OuterLoopTest, AutoDiffDerivativesAreTheHandDerivatives) {
  const double kp = 2.0, td = 0.1, T = 1e-3, err = 0.3, inc = 0.001, rate = 0.5;
  const auto v = outer_loop_pd(OuterLoopGains{kp, td}, make_variable(err, 3, 0),
                               make_variable(inc, 3, 1), make_variable(rate, 3, 2), T);
  EXPECT_DOUBLE_EQ(v.derivatives()[0], kp);
  EXPECT_NEAR(v.derivatives()[1], kp * td / T, 1e-12);
  EXPECT_DOUBLE_EQ(v.derivatives()[2], -kp * td);
  OuterLoopGainsOf<AutoDiff> g{make_variable(kp, 2, 0), make_variable(td, 2, 1)};
  const auto w = outer_loop_pd(g, err, inc, rate, T);
  const double err_rate = inc / T - rate;
  EXPECT_NEAR(w.derivatives()[0], err + td * err_rate, 1e-12);
  EXPECT_NEAR(w.derivatives()[1], kp * err_rate, 1e-12);
}

TEST(OuterLoopTest, IntervalEnclosureContainsSampledPoints) {
  const OuterLoopGains g{10.0, 0.1};
  const Interval err(-0.1, 0.2), inc(-0.001, 0.002), rate(-1.0, 3.0);
  const Interval v = outer_loop_pd(g, err, inc, rate, 1e-3);
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = err.lo() + u(rng) * err.width(), b = inc.lo() + u(rng) * inc.width(),
                 c = rate.lo() + u(rng) * rate.width();
    ASSERT_TRUE(v.contains(outer_loop_pd(g, a, b, c, 1e-3))) << a << " " << b << " " << c;
  }
}

// The yaw wrap on intervals: every point of an interval is shifted by the same n·2π when its
// bounds need the same n, so the interval result contains wrap_to_pi of every point; an
// interval straddling an odd multiple of π (where the wrap jumps by 2π) throws.
TEST(OuterLoopTest, IntervalWrapContainsTheWrapOfEveryPointAndRejectsAStraddleOfPi) {
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const double centre : {0.3, 3.0, -3.0, 6.2, -9.0, 2.0 * kPi, 40.0}) {
    const Interval x(centre - 0.1, centre + 0.1);
    const Interval w = wrap_angle_error(x);
    EXPECT_LE(w.width(), x.width() * (1.0 + 1e-12)) << centre;
    for (int i = 0; i < 1000; ++i) {
      const double p = x.lo() + u(rng) * (x.hi() - x.lo());
      ASSERT_TRUE(w.contains(wrap_to_pi(p))) << centre << " " << p;
    }
  }
  EXPECT_EQ(wrap_angle_error(Interval(-0.5, 0.5)), Interval(-0.5, 0.5));  // no shift: exact
  EXPECT_THROW(wrap_angle_error(Interval(3.1, 3.2)), NumericalFailure);
  EXPECT_THROW(wrap_angle_error(Interval(-3.2, -3.1)), NumericalFailure);
}

// The wrapped PD step on intervals (the yaw axis) contains the double loop's, across the wrap.
TEST(OuterLoopTest, WrappedIntervalLoopContainsTheDoubleLoopAcrossTheWrap) {
  OuterLoopPd pd({1.0, 0.1}, 1e-3, true);
  OuterLoopPdOf<Interval> pi(OuterLoopGains{1.0, 0.1}.cast<Interval>(), Interval(1e-3), true);
  for (int k = 0; k < 50; ++k) {
    // The target crosses π while the measured angle sits near -π: ε = ρ - angle ≈ 2π wraps.
    const double target = kPi - 0.01 + 0.001 * k, angle = -kPi + 0.02, rate = 0.1;
    const double v = pd.step(target, angle, rate);
    const Interval vi =
        pi.step(Interval(target), Interval(angle - 1e-6, angle + 1e-6), Interval(rate));
    ASSERT_TRUE(vi.contains(v)) << k;
  }
}

}  // namespace
}  // namespace qc
