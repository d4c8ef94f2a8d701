// SPDX-License-Identifier: MIT
#include "quadcert/core/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace qc {
namespace {

TEST(AnglesTest, WrapToPiIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(wrap_to_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_to_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_to_pi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_to_pi(0.1 + 4.0 * kPi), 0.1, 1e-14);
}

// wrap_to_pi returns (-π, π] arguments without calling remainder; the result must be the
// remainder form's, bit for bit, there and next to the ends.
TEST(AnglesTest, WrapToPiEqualsTheRemainderFormBitForBit) {
  const auto remainder_form = [](double a) {
    double w = std::remainder(a, 2.0 * kPi);
    if (w <= -kPi) w += 2.0 * kPi;
    return w;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 100000; ++i) {
    const double a = u(rng);
    EXPECT_EQ(wrap_to_pi(a), remainder_form(a)) << a;
  }
  for (double end : {kPi, -kPi, 3.0 * kPi, -3.0 * kPi}) {
    double a = end;
    for (int i = 0; i < 8; ++i) a = std::nextafter(a, -100.0);
    for (int i = 0; i < 17; ++i, a = std::nextafter(a, 100.0)) {
      EXPECT_EQ(wrap_to_pi(a), remainder_form(a)) << a;
    }
  }
  EXPECT_EQ(wrap_to_pi(0.0), 0.0);
}

TEST(AnglesTest, UnwrapNearStaysWithinPiOfTheReference) {
  EXPECT_NEAR(unwrap_near(-kPi + 0.01, kPi - 0.01), kPi + 0.01, 1e-14);
  EXPECT_NEAR(unwrap_near(0.2, 10.0 * kPi), 10.0 * kPi + 0.2, 1e-12);
}

}  // namespace
}  // namespace qc
