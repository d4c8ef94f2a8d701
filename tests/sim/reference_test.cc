// SPDX-License-Identifier: MIT
#include "quadcert/sim/reference.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

TEST(ReferenceTest, PaperSimCircleAndItsDerivatives) {
  ReferenceGenerator g(ReferenceParams{});  // x = 5 sin(0.2t), y = -5 cos(0.2t), z = 5
  const auto r = g.at(2.0);
  EXPECT_NEAR(r.position_m[0], 5 * std::sin(0.4), 1e-14);
  EXPECT_NEAR(r.position_m[1], -5 * std::cos(0.4), 1e-14);
  EXPECT_NEAR(r.position_m[2], 5.0, 0.0);
  EXPECT_NEAR(r.velocity_m_s[0], std::cos(0.4), 1e-14);
  EXPECT_NEAR(r.velocity_m_s[1], std::sin(0.4), 1e-14);
  EXPECT_NEAR(r.accel_m_s2[0], -0.2 * std::sin(0.4), 1e-14);
  EXPECT_NEAR(r.accel_m_s2[1], 0.2 * std::cos(0.4), 1e-14);
}

// The angle of (x^d, y^d) is 0.2t - π/2, so atan2(y^d, x^d) + π/2 = 0.2t: the continuous yaw
// target of §5.1 is the ramp 0.2t, for all t once unwrapped.
TEST(ReferenceTest, TangentYawIsTheContinuousRamp) {
  ReferenceGenerator g(ReferenceParams{});
  for (int k = 0; k <= 40000; ++k) {
    const double t = k * 1e-3;
    ASSERT_NEAR(g.at(t).yaw_rad, 0.2 * t, 1e-9) << t;
  }
}

// As printed, atan(y^d/x^d) + π/2 equals 0.2t only while 0.2t is in [0, π); after x^d crosses
// zero at t = 5π it is 0.2t - π: a jump of π (erratum E3).
TEST(ReferenceTest, PrintedYawJumpsByPiWhenXCrossesZero) {
  ReferenceParams p{};
  p.yaw_mode = YawMode::kTangentPrinted;
  ReferenceGenerator g(p);
  const double t_cross = 5.0 * kPi;
  EXPECT_NEAR(g.at(t_cross - 0.01).yaw_rad, 0.2 * (t_cross - 0.01), 1e-9);
  EXPECT_NEAR(g.at(t_cross + 0.01).yaw_rad, 0.2 * (t_cross + 0.01) - kPi, 1e-9);
}

TEST(ReferenceTest, ConstantYawAndUnknownModeRejected) {
  ReferenceParams p{};
  p.yaw_mode = YawMode::kConstant;
  p.yaw_rad = 0.3;
  ReferenceGenerator g(p);
  EXPECT_EQ(g.at(7.0).yaw_rad, 0.3);
  EXPECT_THROW(parse_yaw_mode("spiral"), std::invalid_argument);
}

}  // namespace
}  // namespace qc
