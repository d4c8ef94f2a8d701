// SPDX-License-Identifier: MIT
#include "control/outer_loop.h"

#include <gtest/gtest.h>

#include "core/scalar.h"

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

}  // namespace
}  // namespace qc
