// SPDX-License-Identifier: MIT
#include "quadcert/core/angles.h"

#include <gtest/gtest.h>

namespace qc {
namespace {

TEST(AnglesTest, WrapToPiIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(wrap_to_pi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_to_pi(-kPi), kPi);
  EXPECT_NEAR(wrap_to_pi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_to_pi(0.1 + 4.0 * kPi), 0.1, 1e-14);
}

TEST(AnglesTest, UnwrapNearStaysWithinPiOfTheReference) {
  EXPECT_NEAR(unwrap_near(-kPi + 0.01, kPi - 0.01), kPi + 0.01, 1e-14);
  EXPECT_NEAR(unwrap_near(0.2, 10.0 * kPi), 10.0 * kPi + 0.2, 1e-12);
}

}  // namespace
}  // namespace qc
