// SPDX-License-Identifier: MIT
#include "quadcert/core/scalar.h"

#include <gtest/gtest.h>

#include "quadcert/core/interval.h"

namespace qc {
namespace {

TEST(ScalarTest, ValueOfADoubleIsItself) { EXPECT_EQ(value_of(-2.5), -2.5); }

TEST(ScalarTest, SignOfIsMinusOneZeroOrOne) {
  EXPECT_EQ(sign_of(-3.0), -1.0);
  EXPECT_EQ(sign_of(0.0), 0.0);
  EXPECT_EQ(sign_of(-0.0), 0.0);
  EXPECT_EQ(sign_of(1e-300), 1.0);
}

TEST(ScalarTest, SquareIsTheProduct) {
  EXPECT_EQ(square(3.0), 9.0);
  EXPECT_EQ(square(-0.1), 0.1 * 0.1);
}

TEST(ScalarTest, OnlyIntervalScalarsAreMarkedAsIntervals) {
  EXPECT_FALSE(IntervalScalar<double>);
  EXPECT_TRUE(IntervalScalar<Interval>);
}

}  // namespace
}  // namespace qc
