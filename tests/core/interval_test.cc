// SPDX-License-Identifier: MIT
#include "core/interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/position_law.h"
#include "lyapunov/position_lyapunov.h"
#include "model/fal.h"

namespace qc {
namespace {

TEST(IntervalTest, ArithmeticEnclosesThePointResults) {
  const Interval a(-1.0, 2.0), b(0.5, 3.0);
  EXPECT_TRUE((a + b).contains(-0.5) && (a + b).contains(5.0));
  EXPECT_TRUE((a - b).contains(-4.0) && (a - b).contains(1.5));
  EXPECT_TRUE((a * b).contains(-3.0) && (a * b).contains(6.0));
  EXPECT_TRUE((a / b).contains(-2.0) && (a / b).contains(4.0));
  // 0.1 + 0.2 is not representable: the enclosure must contain the exact decimal sum's
  // neighbours on both sides of the rounded double.
  const Interval s = Interval(0.1) + Interval(0.2);
  EXPECT_LT(s.lo(), 0.1 + 0.2);
  EXPECT_GT(s.hi(), 0.1 + 0.2);
}

TEST(IntervalTest, DivisionByAnIntervalContainingZeroThrows) {
  EXPECT_THROW(Interval(1.0) / Interval(-1.0, 1.0), NumericalFailure);
}

TEST(IntervalTest, SquareHasNoDependencyProblem) {
  const Interval x(-1.0, 2.0);
  EXPECT_LE(square(x).lo(), 0.0);
  EXPECT_GE(square(x).lo(), -1e-300);
  EXPECT_LT((x * x).lo(), -1.0);  // the naive product is wider
}

TEST(IntervalTest, BranchingOnANonDegenerateIntervalThrows) {
  EXPECT_THROW(value_of(Interval(0.0, 1.0)), NumericalFailure);
  EXPECT_EQ(value_of(Interval(0.25)), 0.25);
}

// The same templated equations on the interval scalar: for random boxes, the interval result
// must contain the double result at random points of the box (style guide item 8).
class IntervalEnclosureTest : public ::testing::Test {
 protected:
  std::mt19937_64 rng{20191201};
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng); }
};

TEST_F(IntervalEnclosureTest, FalEnclosesPointValuesOnBothBranches) {
  for (int trial = 0; trial < 200; ++trial) {
    const double c = uniform(-0.05, 0.05), r = uniform(0.0, 0.03);
    const Interval box(c - r, c + r);
    const Interval y = fal(box, 0.5, 0.01);
    for (int k = 0; k < 20; ++k) {
      const double e = uniform(box.lo(), box.hi());
      ASSERT_TRUE(y.contains(fal(e, 0.5, 0.01))) << e;
    }
  }
}

TEST_F(IntervalEnclosureTest, PositionLawAndV1EncloseTheirDoubleValues) {
  const PositionAxisGains g{5.0, 0.5, 2.3, 7.5};
  for (int trial = 0; trial < 200; ++trial) {
    const double c1 = uniform(-2.0, 2.0), c2 = uniform(-2.0, 2.0), r = uniform(0.0, 0.2);
    const Interval e1(c1 - r, c1 + r), e2(c2 - r, c2 + r);
    const Interval tau = position_virtual_control(g, e1, e2, 0.1);
    const Interval v1 = position_v1(g, e1, e2);
    const Interval v1dot = position_v1_dot_closed_form(g, e1, e2);
    for (int k = 0; k < 20; ++k) {
      const double x1 = uniform(e1.lo(), e1.hi()), x2 = uniform(e2.lo(), e2.hi());
      ASSERT_TRUE(tau.contains(position_virtual_control(g, x1, x2, 0.1)));
      ASSERT_TRUE(v1.contains(position_v1(g, x1, x2)));
      ASSERT_TRUE(v1dot.contains(position_v1_dot_closed_form(g, x1, x2)));
    }
  }
}

TEST_F(IntervalEnclosureTest, AtanStaysWithinHalfPi) {
  const Interval big(1e300, 1e308);
  EXPECT_LE(atan(big).hi(), std::nextafter(kPi / 2.0, 4.0));
  EXPECT_TRUE(atan(big).contains(std::atan(1e300)));
}

}  // namespace
}  // namespace qc
