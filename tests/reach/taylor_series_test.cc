// SPDX-License-Identifier: MIT
#include "quadcert/reach/taylor_series.h"

#include <gtest/gtest.h>

#include <array>

#include "quadcert/core/interval.h"

namespace qc {
namespace {

constexpr std::size_t kP = 6;
using Series = TaylorSeries<double, kP>;
using ISeries = TaylorSeries<Interval, kP>;

/// The series t (c_1 = 1).
template <class S>
S t_series() {
  std::array<typename std::remove_cvref_t<decltype(S()[0])>, kP + 1> c{};
  c[1] = 1.0;
  return S::with_coefficients(c, kP + 1);
}

// (1 + t)(1 - t) = 1 - t², and 1/(1 - t) = Σ t^k: the Cauchy product and the division
// recurrence against the algebra.
TEST(TaylorSeriesTest, ProductAndQuotientFollowTheAlgebra) {
  const Series t = t_series<Series>();
  const Series p = (Series(1.0) + t) * (Series(1.0) - t);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], 0.0);
  EXPECT_EQ(p[2], -1.0);
  for (std::size_t k = 3; k <= kP; ++k) EXPECT_EQ(p[k], 0.0) << k;
  const Series g = Series(1.0) / (Series(1.0) - t);
  for (std::size_t k = 0; k <= kP; ++k) EXPECT_EQ(g[k], 1.0) << k;
  EXPECT_EQ(p.size(), kP + 1);
}

// sin t, cos t and tan t: the Maclaurin coefficients 0, 1, 0, -1/6, 0, 1/120, 0;
// 1, 0, -1/2, 0, 1/24, 0, -1/720; 0, 1, 0, 1/3, 0, 2/15, 0. On interval coefficients each
// encloses the rational.
TEST(TaylorSeriesTest, SinCosAndTanOfTHaveTheirMaclaurinCoefficients) {
  const std::array<double, kP + 1> sin_c{0.0, 1.0, 0.0, -1.0 / 6, 0.0, 1.0 / 120, 0.0};
  const std::array<double, kP + 1> cos_c{1.0, 0.0, -0.5, 0.0, 1.0 / 24, 0.0, -1.0 / 720};
  const std::array<double, kP + 1> tan_c{0.0, 1.0, 0.0, 1.0 / 3, 0.0, 2.0 / 15, 0.0};
  const Series t = t_series<Series>();
  const Series s = sin(t), c = cos(t), q = tan(t);
  const ISeries ti = t_series<ISeries>();
  const ISeries si = sin(ti), ci = cos(ti), qi = tan(ti);
  for (std::size_t k = 0; k <= kP; ++k) {
    EXPECT_NEAR(s[k], sin_c[k], 1e-15) << k;
    EXPECT_NEAR(c[k], cos_c[k], 1e-15) << k;
    EXPECT_NEAR(q[k], tan_c[k], 1e-15) << k;
    // The exact rational is within an ulp of the double written above.
    EXPECT_TRUE(si[k].lo() <= sin_c[k] + 1e-16 && si[k].hi() >= sin_c[k] - 1e-16) << k;
    EXPECT_TRUE(ci[k].lo() <= cos_c[k] + 1e-16 && ci[k].hi() >= cos_c[k] - 1e-16) << k;
    EXPECT_TRUE(qi[k].lo() <= tan_c[k] + 1e-16 && qi[k].hi() >= tan_c[k] - 1e-16) << k;
    EXPECT_LT(si[k].width() + ci[k].width() + qi[k].width(), 1e-14) << k;
  }
}

// A constant has one coefficient; a sum with a longer series takes the longer's length, and
// coefficients beyond the length read 0.
TEST(TaylorSeriesTest, LengthIsTheLongestOperandsAndCoefficientsBeyondAreZero) {
  const Series a(2.0);
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(a[3], 0.0);
  std::array<double, kP + 1> c{};
  c[0] = 1.0;
  c[1] = 3.0;
  const Series b = Series::with_coefficients(c, 2);
  const Series s = a * b + a;
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0], 4.0);
  EXPECT_EQ(s[1], 6.0);
}

}  // namespace
}  // namespace qc
