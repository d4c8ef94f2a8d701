// SPDX-License-Identifier: MIT
#include "control/flight_controller.h"

#include <gtest/gtest.h>

namespace qc {
namespace {

TEST(FlightControllerTest, HoverAtTheReferenceCommandsWeightAndNoTorque) {
  FlightControllerParams p{};
  FlightController c(p, make_adrc_attitude(table2_adrc_params(), 1e-3));
  FlightMeasurement m;
  m.position_m = {1.0, 2.0, 3.0};
  FlightReference r;
  r.position_m = {1.0, 2.0, 3.0};
  for (int k = 0; k < 100; ++k) {
    const FlightCommand cmd = c.step(m, r);
    EXPECT_DOUBLE_EQ(cmd.wrench.thrust_N, p.nominal_mass_kg * p.gravity_m_s2);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(cmd.wrench.torque_Nm[i], 0.0);
      EXPECT_EQ(cmd.target_angle_rad[i], 0.0);
    }
  }
}

TEST(FlightControllerTest, PositiveXErrorTiltsToAccelerateBack) {
  // x > x^d: τ1 < 0, so with ψ = 0 the exact (12) gives θ^d < 0 (ẍ = sinθ cosφ u1 < 0).
  FlightController c(FlightControllerParams{}, make_adrc_attitude(table2_adrc_params(), 1e-3));
  FlightMeasurement m;
  m.position_m = {0.5, 0.0, 0.0};
  const FlightCommand cmd = c.step(m, FlightReference{});
  EXPECT_LT(cmd.virtual_accel[0], 0.0);
  EXPECT_LT(cmd.target_angle_rad[1], 0.0);
  EXPECT_NEAR(cmd.target_angle_rad[0], 0.0, 1e-15);
}

TEST(FlightControllerTest, InvalidPositionGainsAreRejected) {
  FlightControllerParams p;
  p.position.axis[1].l = 0.0;
  EXPECT_THROW(FlightController(p, make_adrc_attitude(table2_adrc_params(), 1e-3)),
               std::invalid_argument);
}

// The attitude controller is a closed set: the flight controller reports which one it runs.
TEST(FlightControllerTest, AttitudeKindIsKept) {
  const FlightController a(FlightControllerParams{},
                           make_adrc_attitude(table2_adrc_params(), 1e-3));
  const FlightController b(FlightControllerParams{}, make_pid_attitude(default_pid_params(), 1e-3));
  EXPECT_EQ(a.attitude().kind(), AttitudeControllerKind::kAdrc);
  EXPECT_EQ(b.attitude().name(), "pid");
  EXPECT_NE(a.attitude().adrc(), nullptr);
  EXPECT_EQ(a.attitude().pid(), nullptr);
}

}  // namespace
}  // namespace qc
