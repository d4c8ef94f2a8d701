// SPDX-License-Identifier: MIT
#include "quadcert/control/attitude.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "quadcert/control/rate_step_response.h"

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

// With an exact observer (z1 = ω, z2 = f) the NLSEF (20) makes the rate error ζ = v - ω obey
// ζ' = -α1·fal(ζ, ½, δ2) whatever b0 (the ESO folds (1/I - b0)·u into f). Outside the knee
// (ζ > δ2, all of the 10-90 % rise on a unit step), d√ζ/dt = -α1/2, so the rise from ζ = 0.9
// to ζ = 0.1 takes t_r = 2(√0.9 - √0.1)/α1: 0.0843 s for α1 = 15, 0.422 s for α1 = 3. The
// sampled loop with a real ESO is within 5 % of it (the ESO's lag and the sampling).
TEST(AttitudeTest, AdrcRiseTimeIsTheExactObserverRiseTime) {
  const auto rise = adrc_rate_rise_times_s();
  const auto p = table2_adrc_params();
  for (int axis = 0; axis < 3; ++axis) {
    const double analytic = 2.0 * (std::sqrt(0.9) - std::sqrt(0.1)) / p[axis].nlsef.alpha1;
    EXPECT_NEAR(rise[axis] / analytic, 1.0, 0.05) << axis_name(axis);
    EXPECT_EQ(rise[axis], adrc_step(axis).rise_time_s) << axis_name(axis);
  }
}

// The PID rate gain follows from the first-order loop I·ω' = K·(v - ω): rise time ln(9)·I/K.
TEST(AttitudeTest, PidRateGainGivesTheAdrcRiseTimeOnAFirstOrderLoop) {
  const auto rise = adrc_rate_rise_times_s();
  const auto pid = default_pid_params();
  for (int axis = 0; axis < 3; ++axis) {
    const double inertia = VehicleParams{}.inertia_kg_m2[axis];
    EXPECT_NEAR(std::log(9.0) * inertia / pid[axis].rate_kp, rise[axis], 1e-12) << axis_name(axis);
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

// ---------------------------------------------------------------------------------------------
// The contract every attitude axis controller must meet (one typed suite over ADRC and PID):
//  - finite commands on a long run of bounded measurements;
//  - reset() restores the initial state: a run after reset repeats the first run bit for bit;
//  - on the single-axis plant (13)-(14) with a constant disturbance f (an unknown torque), the
//    rate loop alone converges to the rate reference (ADRC: the ESO estimates f; PID: the
//    integral), and the angle loop converges to the target angle.

template <class C>
struct AxisFactory;
template <>
struct AxisFactory<AdrcAxisController> {
  static AdrcAxisController make() { return {table2_adrc_params()[kRoll], 1e-3, false}; }
};
template <>
struct AxisFactory<PidAxisController> {
  static PidAxisController make() { return {default_pid_params()[kRoll], 1e-3, false}; }
};

template <class C>
class AxisControllerContract : public ::testing::Test {};
using AxisControllers = ::testing::Types<AdrcAxisController, PidAxisController>;
TYPED_TEST_SUITE(AxisControllerContract, AxisControllers);

/// Closed loop of one roll axis: angle' = rate, rate' = f + u/I (exact for u held over T up to
/// the angle's O(T²), which is the same for every controller).
template <class C>
std::pair<double, double> fly_axis(C& c, double target_rad, double f, int samples) {
  const double T = 1e-3, inertia = VehicleParams{}.inertia_kg_m2[kRoll];
  double angle = 0.0, rate = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double u = c.step({target_rad, angle, rate}).torque_Nm;
    angle += T * rate + 0.5 * T * T * (f + u / inertia);
    rate += T * (f + u / inertia);
  }
  return {angle, rate};
}

TYPED_TEST(AxisControllerContract, CommandsStayFinite) {
  auto c = AxisFactory<TypeParam>::make();
  for (int k = 0; k < 5000; ++k) {
    const AxisCommand cmd = c.step({std::sin(0.001 * k), 0.3 * std::cos(0.002 * k), 2.0});
    ASSERT_TRUE(std::isfinite(cmd.torque_Nm) && std::isfinite(cmd.rate_ref_rad_s)) << k;
  }
}

TYPED_TEST(AxisControllerContract, ResetRepeatsTheFirstRun) {
  auto c = AxisFactory<TypeParam>::make();
  std::vector<double> first;
  for (int k = 0; k < 300; ++k) first.push_back(c.step({0.2, 0.001 * k, 0.1}).torque_Nm);
  c.reset();
  for (int k = 0; k < 300; ++k) ASSERT_EQ(c.step({0.2, 0.001 * k, 0.1}).torque_Nm, first[k]) << k;
}

TYPED_TEST(AxisControllerContract, RateLoopRejectsAConstantDisturbance) {
  auto c = AxisFactory<TypeParam>::make();
  const double T = 1e-3, inertia = VehicleParams{}.inertia_kg_m2[kRoll], f = 20.0, v = 0.5;
  // The slowest pole of either loop is the PID's integral corner, K/I/kPidIntegralCornerRatio
  // = ln 9/(0.084 s)/30 = 0.87/s: after 20 s its share of the initial error is e^-17.
  double rate = 0.0;
  for (int k = 0; k < 20000; ++k) rate += T * (f + c.step_rate(v, rate).torque_Nm / inertia);
  EXPECT_NEAR(rate, v, 1e-3);
}

TYPED_TEST(AxisControllerContract, AngleLoopReachesTheTargetUnderAConstantDisturbance) {
  auto c = AxisFactory<TypeParam>::make();
  // Roll's outer loop (24) has kp = 1/s: after 15 s the error is about e^-15 of the step.
  const auto [angle, rate] = fly_axis(c, 0.1, 20.0, 15000);
  EXPECT_NEAR(angle, 0.1, 1e-3);
  EXPECT_NEAR(rate, 0.0, 1e-3);
}

// The three-axis controllers are the same closed set: both kinds name themselves and reset.
TEST(AttitudeTest, ThreeAxisControllersResetAndName) {
  for (auto c : {make_adrc_attitude(table2_adrc_params(), 1e-3),
                 make_pid_attitude(default_pid_params(), 1e-3)}) {
    const std::array<AxisMeasurement, 3> m{AxisMeasurement{0.1, 0.0, 0.0},
                                           AxisMeasurement{-0.1, 0.0, 0.0},
                                           AxisMeasurement{3.0, -3.0, 0.0}};
    const auto first = c.step(m);
    c.step(m);
    c.reset();
    const auto again = c.step(m);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(again[i].torque_Nm, first[i].torque_Nm) << c.name();
    EXPECT_EQ(c.name(), to_string(c.kind()));
  }
}

}  // namespace
}  // namespace qc
