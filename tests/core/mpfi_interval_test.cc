// SPDX-License-Identifier: MIT
#include "quadcert/core/mpfi_interval.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/model/fal.h"

namespace qc {
namespace {

constexpr long kBits = 200;

TEST(MpfiIntervalTest, ConversionsRoundOutwardAndKeepPrecision) {
  const MpfiInterval third = MpfiInterval(1.0, 1.0, kBits) / MpfiInterval(3.0);
  EXPECT_EQ(third.precision(), kBits);
  const Interval t = third.to_interval();
  EXPECT_LT(t.lo(), t.hi());  // 1/3 is not a double: the doubles on both sides
  EXPECT_EQ(std::nextafter(t.lo(), 1.0), t.hi());
  EXPECT_TRUE(t.contains(1.0 / 3.0));
  const MpfiInterval back(Interval(0.25, 0.5), kBits);
  EXPECT_EQ(back.to_interval(), Interval(0.25, 0.5));
  EXPECT_EQ(MpfiInterval(2.0).precision(), MpfiInterval::kDoublePrecisionBits);
}

TEST(MpfiIntervalTest, HigherPrecisionEnclosuresAreInsideTheDoubleOnes) {
  // sin, atan, log1p, sqrt, pow of a box: the 200-bit enclosure must lie inside the double
  // Interval's (both contain the exact range; MPFI's bounds are tighter).
  const Interval x(0.3, 0.7);
  const MpfiInterval m(x, kBits);
  EXPECT_TRUE(sin(x).contains(sin(m).to_interval()));
  EXPECT_TRUE(atan(x).contains(atan(m).to_interval()));
  EXPECT_TRUE(log1p(x).contains(log1p(m).to_interval()));
  EXPECT_TRUE(sqrt(x).contains(sqrt(m).to_interval()));
  EXPECT_TRUE(pow(x, 0.25).contains(pow(m, 0.25).to_interval()));
  EXPECT_TRUE(pow(x, 3).contains(pow(m, 3).to_interval()));
  EXPECT_TRUE(asin(x).contains(asin(m).to_interval()));
  EXPECT_TRUE(exp(x).contains(exp(m).to_interval()));
  EXPECT_TRUE(atan2(x, x + 1.0).contains(atan2(m, m + 1.0).to_interval()));
  EXPECT_TRUE(fal(x, 0.5, 0.01).contains(fal(m, 0.5, 0.01).to_interval()));
}

TEST(MpfiIntervalTest, DomainsAndDivisionBehaveLikeInterval) {
  EXPECT_THROW(MpfiInterval(1.0) / MpfiInterval(-1.0, 1.0, kBits), NumericalFailure);
  EXPECT_THROW(sqrt(MpfiInterval(-2.0, -1.0, kBits)), NumericalFailure);
  EXPECT_EQ(sqrt(MpfiInterval(-1.0, 4.0, kBits)).to_interval(), Interval(0.0, 2.0));
  EXPECT_THROW(value_of(MpfiInterval(0.0, 1.0, kBits)), NumericalFailure);
  EXPECT_EQ(value_of(MpfiInterval(0.5)), 0.5);
  EXPECT_THROW(MpfiInterval(2.0, 1.0, kBits), InvalidInput);
}

TEST(MpfiIntervalTest, CopiesAndMovesKeepValueAndPrecision) {
  MpfiInterval a(1.0, 2.0, kBits);
  MpfiInterval b = a;
  MpfiInterval c = std::move(b);
  MpfiInterval d;
  d = c;
  EXPECT_EQ(d.precision(), kBits);
  EXPECT_EQ(d.to_interval(), Interval(1.0, 2.0));
  EXPECT_EQ(hull(a, MpfiInterval(5.0)).to_interval(), Interval(1.0, 5.0));
}

}  // namespace
}  // namespace qc
