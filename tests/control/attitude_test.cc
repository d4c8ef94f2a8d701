// SPDX-License-Identifier: MIT
#include "control/attitude.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/rate_step_response.h"

namespace qc {
namespace {

RateStepResult adrc_step(int axis) {
  AdrcAxisController c(table2_adrc_params()[axis], 1e-3, axis == kYaw);
  RateStepOptions o;
  o.inertia_kg_m2 = VehicleParams{}.inertia_kg_m2[axis];
  return rate_step_response([&](double v, double w) { return c.step_rate(v, w).torque_Nm; }, o);
}

RateStepResult pid_step(int axis) {
  PidAxisController c(default_pid_params()[axis], 1e-3, axis == kYaw);
  RateStepOptions o;
  o.inertia_kg_m2 = VehicleParams{}.inertia_kg_m2[axis];
  return rate_step_response([&](double v, double w) { return c.step_rate(v, w).torque_Nm; }, o);
}

// Notes §3: the PID baseline is tuned so that its undisturbed rate-step rise time is within
// 20 % of the ADRC inner loop's. Both are measured here on the same plant.
TEST(AttitudeTest, PidRiseTimeWithin20PercentOfAdrc) {
  for (int axis = 0; axis < 3; ++axis) {
    const double adrc = adrc_step(axis).rise_time_s;
    const double pid = pid_step(axis).rise_time_s;
    ASSERT_TRUE(std::isfinite(adrc)) << axis_name(axis);
    EXPECT_NEAR(pid / adrc, 1.0, 0.2) << axis_name(axis) << ": pid " << pid << " adrc " << adrc;
  }
}

TEST(AttitudeTest, RecordedTuningTargetsAreTheMeasuredAdrcRiseTimes) {
  const double recorded[3] = {kPidTargetRiseTimeRollS, kPidTargetRiseTimePitchS,
                              kPidTargetRiseTimeYawS};
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(adrc_step(axis).rise_time_s, recorded[axis], 2e-3) << axis_name(axis);
  }
}

TEST(AttitudeTest, BothInnerLoopsSettleOnTheStep) {
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(adrc_step(axis).final_rate_rad_s, 1.0, 1e-3) << axis_name(axis);
    EXPECT_NEAR(pid_step(axis).final_rate_rad_s, 1.0, 5e-2) << axis_name(axis);
  }
}

TEST(AttitudeTest, Table2ValuesAreThePapers) {
  const auto p = table2_adrc_params();
  EXPECT_EQ(p[kRoll].eso.beta1, 1.4e3);
  EXPECT_EQ(p[kPitch].eso.beta2, 3.0e4);
  EXPECT_EQ(p[kYaw].eso.beta2, 5.0e3);
  EXPECT_EQ(p[kYaw].nlsef.alpha1, 3.0);
  EXPECT_EQ(p[kYaw].outer.kp, 10.0);
  for (const auto& a : p) EXPECT_EQ(a.eso.b0, 5.0e2);
}

TEST(AttitudeTest, AdrcCommandUsesTheEsoStateBeforeItsUpdate) {
  AdrcAxisController c(table2_adrc_params()[kRoll], 1e-3, false);
  const AxisCommand first = c.step({0.1, 0.0, 0.0});
  EXPECT_EQ(first.z1, 0.0);
  EXPECT_EQ(first.z2, 0.0);
  // v = kp (ε + T_D ε') = 0.1 at the first sample; u = α1 fal(0.1)/b0.
  EXPECT_NEAR(first.rate_ref_rad_s, 0.1, 1e-15);
  EXPECT_NEAR(first.torque_Nm, 15.0 * std::sqrt(0.1) / 500.0, 1e-15);
}

TEST(AttitudeTest, ControllerKindNamesParse) {
  EXPECT_EQ(parse_attitude_controller_kind("adrc"), AttitudeControllerKind::kAdrc);
  EXPECT_EQ(parse_attitude_controller_kind("pid"), AttitudeControllerKind::kPid);
  EXPECT_THROW(parse_attitude_controller_kind("lqr"), std::invalid_argument);
}

}  // namespace
}  // namespace qc
