// SPDX-License-Identifier: MIT
#include "quadcert/core/interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/control/position_law.h"
#include "quadcert/loops/position_lyapunov.h"
#include "quadcert/model/fal.h"

namespace qc {
namespace {

TEST(IntervalTest, ArithmeticEnclosesThePointResults) {
  const Interval a(-1.0, 2.0), b(0.5, 3.0);
  EXPECT_TRUE((a + b).contains(-0.5) && (a + b).contains(5.0));
  EXPECT_TRUE((a - b).contains(-4.0) && (a - b).contains(1.5));
  EXPECT_TRUE((a * b).contains(-3.0) && (a * b).contains(6.0));
  EXPECT_TRUE((a / b).contains(-2.0) && (a / b).contains(4.0));
  // The exact sum of the doubles 0.1 and 0.2 is not a double (its last bit falls off): the
  // enclosure is the two doubles around it, one of them the rounded sum.
  const Interval s = Interval(0.1) + Interval(0.2);
  EXPECT_EQ(std::nextafter(s.lo(), 1.0), s.hi());
  EXPECT_TRUE(s.lo() == 0.1 + 0.2 || s.hi() == 0.1 + 0.2);
}

TEST(IntervalTest, DivisionByAnIntervalContainingZeroThrows) {
  EXPECT_THROW(Interval(1.0) / Interval(-1.0, 1.0), NumericalFailure);
}

TEST(IntervalTest, SquareHasNoDependencyProblem) {
  const Interval x(-1.0, 2.0);
  EXPECT_EQ(square(x).lo(), 0.0);
  EXPECT_EQ(square(x).hi(), 4.0);
  EXPECT_LT((x * x).lo(), -1.0);  // the naive product is wider
}

TEST(IntervalTest, ExactResultsStayExact) {
  // Every one of these results is a double, so the enclosure must be that point.
  EXPECT_EQ(square(Interval(-1.0, 1.0)), Interval(0.0, 1.0));
  EXPECT_EQ(sqrt(square(Interval(3.0)) + square(Interval(4.0))), Interval(5.0));
  EXPECT_EQ(Interval(0.5) + Interval(0.25), Interval(0.75));
  EXPECT_EQ(Interval(3.0) * Interval(-7.0), Interval(-21.0));
  EXPECT_EQ(Interval(1.0) / Interval(4.0), Interval(0.25));
  EXPECT_EQ(Interval(0.0) * Interval::whole(), Interval(0.0));
  EXPECT_EQ(pow(Interval(-2.0, 3.0), 3), Interval(-8.0, 27.0));
  EXPECT_EQ(pow(Interval(-2.0, 3.0), 2), Interval(0.0, 9.0));
  EXPECT_EQ(sin(Interval(0.0)), Interval(0.0));
  EXPECT_EQ(cos(Interval(0.0)), Interval(1.0));
  EXPECT_EQ(exp(Interval(0.0)), Interval(1.0));
  EXPECT_EQ(log(Interval(1.0)), Interval(0.0));
  EXPECT_EQ(atan(Interval(0.0)), Interval(0.0));
  EXPECT_EQ(pow(Interval(4.0, 9.0), 0.5), Interval(2.0, 3.0));
}

TEST(IntervalTest, InexactResultsWidenByOneUlpOnTheirSide) {
  // 1/3 rounds down to the nearest double d < 1/3, so the enclosure is [d, next(d)].
  const Interval third = Interval(1.0) / Interval(3.0);
  EXPECT_EQ(third.lo(), 1.0 / 3.0);
  EXPECT_EQ(third.hi(), std::nextafter(1.0 / 3.0, 1.0));
  // sqrt(2) is irrational: the enclosure is the two doubles around it.
  const Interval r2 = sqrt(Interval(2.0));
  EXPECT_LT(r2.lo(), r2.hi());
  EXPECT_EQ(std::nextafter(r2.lo(), 2.0), r2.hi());
  EXPECT_LT(r2.lo() * r2.lo(), 2.0 + 1e-15);
}

TEST(IntervalTest, HullIntersectBisectMidRad) {
  const Interval a(-1.0, 2.0), b(1.0, 5.0);
  EXPECT_EQ(hull(a, b), Interval(-1.0, 5.0));
  ASSERT_TRUE(intersect(a, b).has_value());
  EXPECT_EQ(*intersect(a, b), Interval(1.0, 2.0));
  EXPECT_FALSE(intersect(a, Interval(3.0, 4.0)).has_value());
  const auto [l, r] = bisect(a);
  EXPECT_EQ(l, Interval(-1.0, 0.5));
  EXPECT_EQ(r, Interval(0.5, 2.0));
  EXPECT_EQ(a.mid(), 0.5);
  EXPECT_EQ(a.rad(), 1.5);
  EXPECT_EQ(a.width(), 3.0);
  EXPECT_TRUE(a.contains(Interval(0.0, 1.0)));
  EXPECT_FALSE(a.interior_contains(Interval(-1.0, 1.0)));
  EXPECT_TRUE(is_subset(Interval(0.0, 1.0), a));
  EXPECT_EQ(Interval::whole().mid(), 0.0);
  EXPECT_EQ(min(a, b), Interval(-1.0, 2.0));
  EXPECT_EQ(max(a, b), Interval(1.0, 5.0));
}

TEST(IntervalTest, SinAndCosContainTheirExtremaInside) {
  // [1, 2] contains π/2: sin reaches 1 there; sin(1), sin(2) are both < 1.
  EXPECT_EQ(sin(Interval(1.0, 2.0)).hi(), 1.0);
  EXPECT_GT(sin(Interval(1.0, 2.0)).lo(), 0.84);
  // [3, 3.5] contains π: cos reaches -1 there.
  EXPECT_EQ(cos(Interval(3.0, 3.5)).lo(), -1.0);
  // [0.1, 1.5] contains no extremum of sin: the range is [sin 0.1, sin 1.5] (widened).
  const Interval s = sin(Interval(0.1, 1.5));
  EXPECT_LT(s.hi(), 1.0);
  EXPECT_NEAR(s.lo(), std::sin(0.1), 1e-15);
  EXPECT_EQ(sin(Interval(0.0, 7.0)), Interval(-1.0, 1.0));
  EXPECT_EQ(cos(Interval(1e300, 1.1e300)), Interval(-1.0, 1.0));
}

TEST(IntervalTest, Atan2FromCornersOrTheWholeCircle) {
  const Interval q = atan2(Interval(1.0, 2.0), Interval(1.0, 2.0));
  EXPECT_NEAR(q.lo(), std::atan2(1.0, 2.0), 1e-15);
  EXPECT_NEAR(q.hi(), std::atan2(2.0, 1.0), 1e-15);
  // Upper half plane crossing x = 0: from atan2(1, 1) to atan2(1, -1).
  const Interval u = atan2(Interval(1.0, 2.0), Interval(-1.0, 1.0));
  EXPECT_NEAR(u.lo(), kPi / 4.0, 4e-15);  // within the 4-ulp widening
  EXPECT_NEAR(u.hi(), 3.0 * kPi / 4.0, 4e-15);
  // Touching the negative x axis from above ends at π; straddling it gives the whole circle.
  EXPECT_TRUE(atan2(Interval(0.0, 1.0), Interval(-2.0, -1.0)).contains(kPi));
  EXPECT_LE(atan2(Interval(-1.0, 1.0), Interval(-2.0, -1.0)).lo(), -kPi);
  EXPECT_EQ(atan2(Interval(0.0), Interval(1.0, 2.0)), Interval(0.0));
}

TEST(IntervalTest, DomainsAreIntersectedAndEmptyOnesThrow) {
  EXPECT_EQ(sqrt(Interval(-1e-17, 4.0)), Interval(0.0, 2.0));
  EXPECT_THROW(sqrt(Interval(-2.0, -1.0)), NumericalFailure);
  EXPECT_THROW(asin(Interval(1.5, 2.0)), NumericalFailure);
  EXPECT_THROW(log1p(Interval(-3.0, -2.0)), NumericalFailure);
  EXPECT_TRUE(asin(Interval(0.5, 3.0)).contains(kPi / 2.0));
  EXPECT_EQ(log(Interval(0.0, 1.0)).lo(), -std::numeric_limits<double>::infinity());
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

TEST_F(IntervalEnclosureTest, FalWithAnIntervalDeltaEnclosesEveryDelta) {
  for (int trial = 0; trial < 200; ++trial) {
    const double c = uniform(-0.05, 0.05), r = uniform(0.0, 0.03);
    const double d0 = uniform(0.0, 0.04), dr = uniform(0.0, 0.01);
    const Interval box(c - r, c + r), delta(d0, d0 + dr);
    const Interval y = fal(box, 0.5, delta);
    for (int k = 0; k < 20; ++k) {
      const double e = uniform(box.lo(), box.hi()), d = uniform(delta.lo(), delta.hi());
      ASSERT_TRUE(y.contains(fal(e, 0.5, d))) << e << " " << d;
    }
  }
}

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
