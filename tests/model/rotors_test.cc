// SPDX-License-Identifier: MIT
#include "model/rotors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

TEST(RotorsTest, AllocationInvertsTheMixingMatrix) {
  const RotorParams r{};
  const Wrench<double> cmd{4.905, {0.01, -0.02, 0.001}};
  const auto w = speed_sq_from_wrench(r, cmd);
  const auto back = wrench_from_speed_sq(r, w);
  EXPECT_NEAR(back.thrust_N, cmd.thrust_N, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.torque_Nm[i], cmd.torque_Nm[i], 1e-14);
}

TEST(RotorsTest, MixingMatrixRowsAreThePlusLayout) {
  // Notes §3: M1 = L kf (w4 - w2), M2 = L kf (w3 - w1), M3 = km (-w1 + w2 - w3 + w4).
  const RotorParams r{};
  const auto only4 = wrench_from_speed_sq<double>(r, {0.0, 0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(only4.thrust_N, r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[0], r.arm_length_m * r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[1], 0.0);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[2], r.drag_coeff_N_m_s2);
  const auto only1 = wrench_from_speed_sq<double>(r, {1.0, 0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(only1.torque_Nm[1], -r.arm_length_m * r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only1.torque_Nm[2], -r.drag_coeff_N_m_s2);
}

TEST(RotorsTest, UnsaturatedAllocationAppliesTheCommand) {
  const RotorParams r{};
  // Hover: w = mg/(4 kf) for every rotor, Ω = sqrt(w) ~ 1011 rad/s < Ω_max.
  const Allocation a = allocate(r, {0.5 * 9.81, {0.0, 0.0, 0.0}});
  EXPECT_FALSE(a.saturated);
  for (double s : a.speed_rad_s) EXPECT_NEAR(s, std::sqrt(0.5 * 9.81 / (4 * 1.2e-6)), 1e-9);
  EXPECT_NEAR(a.gyro_speed_rad_s, 0.0, 1e-9);
  EXPECT_NEAR(a.applied.thrust_N, 0.5 * 9.81, 1e-12);
}

TEST(RotorsTest, ClampingKeepsSpeedsInRangeAndFlagsSaturation) {
  const RotorParams r{};
  // A roll torque larger than L kf Ω_max² = 0.6 N·m cannot be produced.
  const Allocation a = allocate(r, {4.905, {5.0, 0.0, 0.0}});
  EXPECT_TRUE(a.saturated);
  for (double s : a.speed_rad_s) {
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, r.max_speed_rad_s);
  }
  // With w2 clamped to 0 and w4 to Ω_max², the applied roll torque is the largest possible.
  EXPECT_NEAR(a.applied.torque_Nm[0],
              r.arm_length_m * r.thrust_coeff_N_s2 * r.max_speed_rad_s * r.max_speed_rad_s, 1e-12);
  // The applied wrench is the wrench of the clamped speeds.
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) w[i] = a.speed_rad_s[i] * a.speed_rad_s[i];
  const auto expected = wrench_from_speed_sq(r, w);
  EXPECT_NEAR(a.applied.thrust_N, expected.thrust_N, 1e-9);
}

TEST(RotorsTest, NegativeThrustClampsToZeroSpeeds) {
  const Allocation a = allocate(RotorParams{}, {-1.0, {0.0, 0.0, 0.0}});
  EXPECT_TRUE(a.saturated);
  EXPECT_DOUBLE_EQ(a.applied.thrust_N, 0.0);
}

}  // namespace
}  // namespace qc
