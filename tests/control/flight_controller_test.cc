// SPDX-License-Identifier: MIT
#include "quadcert/control/flight_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"
#include "scalar_test_util.h"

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

// ---------------------------------------------------------------------------------------------
// FlightControllerOf<S>: the same template on double, AutoDiff and Interval.

constexpr double kT = 1e-3;  // sample period of the tests [s] (the paper's §5.1 T)

/// The attitude controller of `kind` with the project's default gains on scalar `S`.
template <class S>
AttitudeControllerOf<S> attitude_of(AttitudeControllerKind kind) {
  using A = AttitudeControllerOf<S>;
  if (kind == AttitudeControllerKind::kAdrc) {
    const auto d = table2_adrc_params();
    return A(typename A::Adrc(std::array{d[0].cast<S>(), d[1].cast<S>(), d[2].cast<S>()}, S(kT)));
  }
  const auto d = default_pid_params();
  return A(typename A::Pid(std::array{d[0].cast<S>(), d[1].cast<S>(), d[2].cast<S>()}, S(kT)));
}

/// Sample k of a measured flight near the reference (position, velocity, angles and rates that
/// move; yaw measured near -3.1 rad while the reference yaw is +3.1 rad, so that the yaw error
/// wraps), plus `offset` on every component.
FlightMeasurement flight_measurement(int k, double offset = 0.0) {
  const double t = k * kT;
  FlightMeasurement m;
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = 0.05 * (i + 1) * std::cos(3.0 * t) + offset;
    m.velocity_m_s[i] = -0.1 * std::sin(2.0 * t + i) + offset;
    m.angle_rad[i] = 0.02 * std::sin(5.0 * t + i) + offset;
    m.rate_rad_s[i] = 0.3 * std::cos(4.0 * t + i) + offset;
  }
  m.angle_rad[2] = -3.1 + 0.01 * t + offset;
  return m;
}

FlightReference flight_reference() {
  FlightReference r;
  r.accel_m_s2 = {0.1, -0.2, 0.0};
  r.yaw_rad = 3.1;
  return r;
}

template <class S>
FlightMeasurementOf<S> as_scalar(const FlightMeasurement& m) {
  FlightMeasurementOf<S> out;
  for (int i = 0; i < 3; ++i) {
    out.position_m[i] = S(m.position_m[i]);
    out.velocity_m_s[i] = S(m.velocity_m_s[i]);
    out.angle_rad[i] = S(m.angle_rad[i]);
    out.rate_rad_s[i] = S(m.rate_rad_s[i]);
  }
  return out;
}

template <class S>
class FlightControllerTypedTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, AutoDiff, Interval>;
TYPED_TEST_SUITE(FlightControllerTypedTest, Scalars);

// GIVEN the same point measurements on every scalar, for ADRC and PID
// WHEN the controller runs 50 samples
// THEN each command (thrust, torques, target angles, τ, and the ESO state of ADRC) equals the
// double controller's on double and AD (values) and contains it on intervals.
TYPED_TEST(FlightControllerTypedTest, PointMeasurementsGiveTheDoubleCommand) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    FlightController d(FlightControllerParams{}, attitude_of<double>(kind));
    FlightControllerOf<S> c(FlightControllerParams{}, attitude_of<S>(kind));
    for (int k = 0; k < 50; ++k) {
      const FlightMeasurement m = flight_measurement(k);
      const FlightCommand cd = d.step(m, flight_reference());
      const FlightCommandOf<S> cs = c.step(as_scalar<S>(m), flight_reference());
      ASSERT_TRUE(Ops::encloses(cs.wrench.thrust_N, cd.wrench.thrust_N)) << k;
      ASSERT_TRUE(Ops::encloses(cs.thrust_accel, cd.thrust_accel)) << k;
      for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(Ops::encloses(cs.wrench.torque_Nm[i], cd.wrench.torque_Nm[i])) << k << i;
        ASSERT_TRUE(Ops::encloses(cs.virtual_accel[i], cd.virtual_accel[i])) << k << i;
        ASSERT_TRUE(Ops::encloses(cs.target_angle_rad[i], cd.target_angle_rad[i])) << k << i;
        ASSERT_TRUE(Ops::encloses(cs.axis[i].rate_ref_rad_s, cd.axis[i].rate_ref_rad_s)) << k;
        if (kind == AttitudeControllerKind::kAdrc) {
          ASSERT_TRUE(Ops::encloses(cs.axis[i].z1, cd.axis[i].z1)) << k << i;
          ASSERT_TRUE(Ops::encloses(cs.axis[i].z2, cd.axis[i].z2)) << k << i;
        }
      }
    }
  }
}

// GIVEN hover at the reference with ψ^d = 0 and the ESO at zero
// WHEN the measured x is an AD variable
// THEN the derivatives are the chain of the hand derivatives at e = 0: ∂τ1/∂x = -m1·k1 (9);
// ∂θ^d/∂x = ∂τ1/∂x / g (exact (12): atan2(τ1, τ3 + g) with τ1 = τ3 = 0); ∂u1/∂x = τ1/u1 = 0,
// so ∂F/∂x = 0; at the first sample ε' = -rate, so ∂v/∂x = kp·∂θ^d/∂x (24); the NLSEF (20) is
// on fal's linear branch (|v - z1| = 0 <= δ2), slope δ2^(σ1-1), so ∂M2/∂x = α1·δ2^(σ1-1)·∂v/∂x/b0.
TEST(FlightControllerTest, AutoDiffDerivativeWithRespectToPositionIsTheHandDerivative) {
  const FlightControllerParams p{};
  FlightControllerOf<AutoDiff> c(p, attitude_of<AutoDiff>(AttitudeControllerKind::kAdrc));
  FlightMeasurementOf<AutoDiff> m;
  m.position_m[0] = make_variable(0.0, 1, 0);
  const FlightCommandOf<AutoDiff> cmd = c.step(m, FlightReference{});
  const PositionAxisGains& gx = p.position.axis[0];
  const AdrcAxisParams pitch = table2_adrc_params()[kPitch];
  const double dtau1 = -gx.m * gx.k;
  const double dtheta = dtau1 / p.gravity_m_s2;
  const double dv = pitch.outer.kp * dtheta;
  const double dm2 = pitch.nlsef.alpha1 * std::pow(pitch.nlsef.delta2, pitch.nlsef.sigma1 - 1.0) *
                     dv / pitch.eso.b0;
  EXPECT_NEAR(cmd.virtual_accel[0].derivative(0), dtau1, 1e-12);
  EXPECT_NEAR(cmd.target_angle_rad[1].derivative(0), dtheta, 1e-12);
  EXPECT_NEAR(cmd.wrench.thrust_N.derivative(0), 0.0, 1e-12);
  EXPECT_NEAR(cmd.axis[kPitch].rate_ref_rad_s.derivative(0), dv, 1e-12);
  EXPECT_NEAR(cmd.wrench.torque_Nm[kPitch].derivative(0), dm2, 1e-12);
  EXPECT_EQ(cmd.wrench.torque_Nm[kRoll].derivative(0), 0.0);
}

// GIVEN the flight sequence (away from the fal kinks and from the yaw wrap's jump)
// WHEN every measured component carries one AD offset variable, for 30 samples
// THEN the derivative of each command with respect to the offset matches the central finite
// difference of double controllers run on offsets ±h.
TEST(FlightControllerTest, AutoDiffDerivativeMatchesCentralFiniteDifferences) {
  // h balances the truncation error O(h²) of the central difference against the rounding error
  // O(eps/h); both are near 1e-10 relative at h = 1e-6 for commands of order 1.
  constexpr double kStep = 1e-6;
  constexpr double kTolerance = 1e-6;  // relative to max(1, |derivative|)
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    FlightControllerOf<AutoDiff> c(FlightControllerParams{}, attitude_of<AutoDiff>(kind));
    FlightController plus(FlightControllerParams{}, attitude_of<double>(kind));
    FlightController minus(FlightControllerParams{}, attitude_of<double>(kind));
    for (int k = 0; k < 30; ++k) {
      FlightMeasurementOf<AutoDiff> m = as_scalar<AutoDiff>(flight_measurement(k));
      for (int i = 0; i < 3; ++i) {
        m.position_m[i] += make_variable(0.0, 1, 0);
        m.velocity_m_s[i] += make_variable(0.0, 1, 0);
        m.angle_rad[i] += make_variable(0.0, 1, 0);
        m.rate_rad_s[i] += make_variable(0.0, 1, 0);
      }
      const auto ca = c.step(m, flight_reference());
      const auto cp = plus.step(flight_measurement(k, kStep), flight_reference());
      const auto cm = minus.step(flight_measurement(k, -kStep), flight_reference());
      const auto check = [&](const AutoDiff& a, double p, double q, const char* what) {
        const double fd = (p - q) / (2.0 * kStep);
        EXPECT_NEAR(a.derivative(0), fd, kTolerance * std::max(1.0, std::abs(fd)))
            << to_string(kind) << " " << what << " sample " << k;
      };
      check(ca.wrench.thrust_N, cp.wrench.thrust_N, cm.wrench.thrust_N, "thrust");
      for (int i = 0; i < 3; ++i)
        check(ca.wrench.torque_Nm[i], cp.wrench.torque_Nm[i], cm.wrench.torque_Nm[i], "torque");
    }
  }
}

// GIVEN boxes of measurements of half-width 1e-4 around the flight sequence (the measured yaw
// near -3.1 rad: the yaw error wraps, and the box stays clear of ±π)
// WHEN the interval controller runs 20 samples on the boxes
// THEN every command contains the command of double controllers run on random points of the
// boxes (each point sequence drawn independently per sample).
TEST(FlightControllerTest, IntervalCommandContainsTheCommandsOfPointsOfTheBox) {
  constexpr double kHalfWidth = 1e-4;
  constexpr int kSamples = 20, kPoints = 200;
  for (const auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    FlightControllerOf<Interval> c(FlightControllerParams{}, attitude_of<Interval>(kind));
    std::vector<FlightController> points(
        kPoints, FlightController(FlightControllerParams{}, attitude_of<double>(kind)));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-kHalfWidth, kHalfWidth);
    for (int k = 0; k < kSamples; ++k) {
      const FlightMeasurement mid = flight_measurement(k);
      FlightMeasurementOf<Interval> box;
      const auto widen = [](double v) { return Interval(v - kHalfWidth, v + kHalfWidth); };
      for (int i = 0; i < 3; ++i) {
        box.position_m[i] = widen(mid.position_m[i]);
        box.velocity_m_s[i] = widen(mid.velocity_m_s[i]);
        box.angle_rad[i] = widen(mid.angle_rad[i]);
        box.rate_rad_s[i] = widen(mid.rate_rad_s[i]);
      }
      const FlightCommandOf<Interval> ci = c.step(box, flight_reference());
      for (auto& point : points) {
        FlightMeasurement m = mid;
        for (int i = 0; i < 3; ++i) {
          m.position_m[i] += u(rng);
          m.velocity_m_s[i] += u(rng);
          m.angle_rad[i] += u(rng);
          m.rate_rad_s[i] += u(rng);
        }
        const FlightCommand cd = point.step(m, flight_reference());
        ASSERT_TRUE(ci.wrench.thrust_N.contains(cd.wrench.thrust_N)) << k;
        for (int i = 0; i < 3; ++i) {
          ASSERT_TRUE(ci.wrench.torque_Nm[i].contains(cd.wrench.torque_Nm[i]))
              << to_string(kind) << " sample " << k << " axis " << i;
          ASSERT_TRUE(ci.target_angle_rad[i].contains(cd.target_angle_rad[i])) << k << i;
        }
      }
    }
  }
}

// The PID baseline has no observer: its z1, z2 are NaN on double, and the whole line on
// intervals (an interval cannot hold NaN; the whole line says nothing).
TEST(FlightControllerTest, PidHasNoObserverStateOnAnyScalar) {
  FlightController d(FlightControllerParams{}, attitude_of<double>(AttitudeControllerKind::kPid));
  FlightControllerOf<Interval> i(FlightControllerParams{},
                                 attitude_of<Interval>(AttitudeControllerKind::kPid));
  const FlightCommand cd = d.step(FlightMeasurement{}, FlightReference{});
  const FlightCommandOf<Interval> ci = i.step(FlightMeasurementOf<Interval>{}, FlightReference{});
  EXPECT_TRUE(std::isnan(cd.axis[0].z1));
  EXPECT_EQ(ci.axis[0].z1.lo(), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(ci.axis[0].z2.hi(), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace qc
