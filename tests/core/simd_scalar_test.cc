// SPDX-License-Identifier: MIT
#include "quadcert/core/simd_scalar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "quadcert/control/position_law.h"

namespace qc {
namespace {

/// Distance in units in the last place between two doubles of the same sign.
double ulp_distance(double a, double b) {
  if (a == b) return 0.0;
  const double ulp =
      std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / ulp;
}

TEST(FastAtanTest, WithinTwoUlpOfStdAtanOverTheLine) {
  // Cephes documents 1.9e-16 peak relative error (< 2 ulp); sample every range of the
  // reduction (|x| < 0.66, up to tan(3π/8), beyond) and magnitudes 1e-300 .. 1e300.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> expo(-300.0, 300.0), lin(-3.0, 3.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = (i % 2 == 0) ? std::copysign(std::pow(10.0, expo(rng)), lin(rng)) : lin(rng);
    worst = std::fmax(worst, ulp_distance(atan_fast(x), std::atan(x)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(atan_fast(0.0), 0.0);
  EXPECT_NEAR(atan_fast(1.0), kPi / 4, 1e-16);
  EXPECT_NEAR(atan_fast(-1e300), -kPi / 2, 1e-16);
}

TEST(FastAtanTest, Log1pWithinTwoUlpOfStdLog1pOnTheHalfLine) {
  // fdlibm documents < 1 ulp for its log1p method; sample [0, 3] uniformly (the reduction's
  // k = 0, 1, 2) and magnitudes 1e-300 .. 1e300 (every k, the rounding correction c).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> expo(-300.0, 300.0), lin(0.0, 3.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double u = (i % 2 == 0) ? std::pow(10.0, expo(rng)) : lin(rng);
    worst = std::fmax(worst, ulp_distance(log1p_fast(u), std::log1p(u)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(log1p_fast(0.0), 0.0);
  EXPECT_EQ(log1p_fast(1e-320), 1e-320);  // subnormal: ln(1 + u) = u to the last bit
  EXPECT_EQ(log1p_fast(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  // Outside the documented domain the answer is NaN, never a wrong number.
  EXPECT_TRUE(std::isnan(log1p_fast(-0.5)));
  EXPECT_TRUE(std::isnan(log1p_fast(std::numeric_limits<double>::quiet_NaN())));
}

TEST(FastAtanTest, EveryLaneOfAPackAgreesBitForBitWithTheScalar) {
  // The checker's results must not depend on which lane a trajectory runs in.
  constexpr int kLanes = 8;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lin(-5.0, 5.0);
  for (int rep = 0; rep < 100; ++rep) {
    Fast<kLanes> x;
    for (int j = 0; j < kLanes; ++j) x.set_lane(j, lin(rng));
    const Fast<kLanes> a = atan(x), l = log1p(x * x);
    for (int j = 0; j < kLanes; ++j) {
      EXPECT_EQ(a.lane(j), atan_fast(x.lane(j)));
      EXPECT_EQ(l.lane(j), log1p_fast(x.lane(j) * x.lane(j)));
    }
  }
}

TEST(FastAtanTest, VirtualControlOnFastScalarMatchesDouble) {
  const PositionAxisGains g{5.0, 0.5, 2.3, 7.5};
  for (double e1 : {-3.0, -0.01, 0.0, 0.4, 2.0}) {
    for (double e2 : {-1.0, 0.0, 0.05, 3.0}) {
      const double a = position_virtual_control(g, e1, e2, 0.3);
      const double b = position_virtual_control(g, FastAtanReal(e1), FastAtanReal(e2), 0.3).v;
      EXPECT_NEAR(a, b, 1e-14);
    }
  }
}

}  // namespace
}  // namespace qc
