// SPDX-License-Identifier: MIT
#include "quadcert/control/target_angles.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/model/plant.h"

namespace qc {
namespace {

constexpr double kG = 9.81;

// Round trip: put φ^d, θ^d, u1 back into (1)-(3) and recover (τ1, τ2, τ3 + g).
void expect_round_trip(double t1, double t2, double t3, double yaw, double tol) {
  const auto a = target_attitude(t1, t2, t3, yaw, kG, TargetAngleForm::kExact);
  const auto f = thrust_acceleration(a.roll_rad, a.pitch_rad, yaw, a.thrust_accel);
  EXPECT_NEAR(f[0], t1, tol);
  EXPECT_NEAR(f[1], t2, tol);
  EXPECT_NEAR(f[2], t3 + kG, tol);
}

TEST(TargetAnglesTest, ExactFormRoundTripsThroughEquations1To3) {
  for (double yaw : {0.0, 0.7, -2.0, 3.1}) {
    for (double t1 : {-6.0, -0.3, 0.0, 2.0, 8.0}) {
      for (double t2 : {-4.0, 0.0, 1.5}) {
        for (double t3 : {-8.0, 0.0, 5.0}) expect_round_trip(t1, t2, t3, yaw, 1e-12);
      }
    }
  }
}

TEST(TargetAnglesTest, PrintedEquation12FailsTheRoundTrip) {
  // ψ = 0, τ2 = τ3 = 0, τ1 = 3: (11) gives φ^d = 0; the exact pitch is atan(3/g) and the
  // printed (12) gives atan(3/u1) with u1 = sqrt(9 + g²) — the argument is sinθ, not tanθ.
  const auto exact = target_attitude(3.0, 0.0, 0.0, 0.0, kG, TargetAngleForm::kExact);
  const auto printed = target_attitude(3.0, 0.0, 0.0, 0.0, kG, TargetAngleForm::kPrinted);
  EXPECT_NEAR(exact.pitch_rad, std::atan(3.0 / kG), 1e-15);
  EXPECT_NEAR(printed.pitch_rad, std::atan(3.0 / std::sqrt(9.0 + kG * kG)), 1e-15);
  const auto f =
      thrust_acceleration(printed.roll_rad, printed.pitch_rad, 0.0, printed.thrust_accel);
  // The printed form under-tilts: the realised horizontal acceleration is u1·sin(atan(sinθ)).
  EXPECT_GT(std::abs(f[0] - 3.0), 0.1);
  // Both forms agree to first order for small tilt: relative error ~ θ²/2.
  const auto e_small = target_attitude(0.01, 0.0, 0.0, 0.0, kG, TargetAngleForm::kExact);
  const auto p_small = target_attitude(0.01, 0.0, 0.0, 0.0, kG, TargetAngleForm::kPrinted);
  EXPECT_NEAR(e_small.pitch_rad, p_small.pitch_rad, 1e-9);
}

TEST(TargetAnglesTest, Equation11IsExactAsPrinted) {
  // Roll from (11) with a pure lateral demand at ψ = 0: τ2 = -u1 sinφ.
  const auto a = target_attitude(0.0, -2.0, 0.0, 0.0, kG, TargetAngleForm::kExact);
  EXPECT_NEAR(a.roll_rad, std::asin(2.0 / std::sqrt(4.0 + kG * kG)), 1e-15);
  EXPECT_NEAR(a.pitch_rad, 0.0, 1e-15);
}

TEST(TargetAnglesTest, FormNamesParseAndUnknownIsRejected) {
  EXPECT_EQ(parse_target_angle_form("exact"), TargetAngleForm::kExact);
  EXPECT_EQ(parse_target_angle_form("printed"), TargetAngleForm::kPrinted);
  EXPECT_THROW(parse_target_angle_form("approx"), std::invalid_argument);
}

}  // namespace
}  // namespace qc
