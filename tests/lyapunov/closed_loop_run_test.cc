// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/closed_loop_run.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

// Hover at the reference is an exact equilibrium of plant and controller (ClosedLoopTest): the
// realised acceleration equals τ = 0, every V1 is 0 and nothing diverges.
TEST(ClosedLoopRunTest, HoverHasNoAccelerationDeviationAndZeroV1) {
  ClosedLoopSetup s;
  s.reference.x_amplitude_m = 0.0;
  s.reference.y_amplitude_m = 0.0;
  s.reference.yaw_mode = YawMode::kConstant;
  s.initial.position_m = {s.reference.x_center_m, s.reference.y_center_m, s.reference.z_m};
  LyapunovCheckOptions o;
  o.closed_horizon_s = 1.0;
  ClosedLoopSeries ser;
  const ClosedLoopRun r = run_closed_loop(s, o, 0, &ser);
  EXPECT_FALSE(r.diverged) << r.reason;
  EXPECT_EQ(r.samples, std::lround(o.closed_horizon_s / s.sample_period_s));
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(r.accel_finite[a]);
    EXPECT_LT(r.accel_err_max[a], 1e-9) << a;
    ASSERT_EQ(ser.v1[a].size(), std::size_t(r.samples));
    EXPECT_LT(std::abs(ser.v1[a][10][0]), 1e-12);
  }
}

// From rest on the circle the x error starts at -1 m/s (F1): V1 is positive there and V1 along
// the realised acceleration is what the series hold.
TEST(ClosedLoopRunTest, SeriesHoldV1OfTheLoggedErrors) {
  ClosedLoopSetup s;
  LyapunovCheckOptions o;
  o.closed_horizon_s = 0.5;
  ClosedLoopSeries ser;
  const ClosedLoopRun r = run_closed_loop(s, o, 0, &ser);
  ASSERT_FALSE(r.diverged);
  const auto& row = ser.pos[0][5];
  EXPECT_DOUBLE_EQ(ser.v1[0][5][0], position_v1(s.position.axis[0], row.e1, row.e2));
  EXPECT_GT(ser.v1[0][5][0], 0.0);
  EXPECT_GT(r.accel_err_max[0], 0.0);
  EXPECT_TRUE(r.adrc);
}

}  // namespace
}  // namespace qc
