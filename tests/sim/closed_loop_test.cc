// SPDX-License-Identifier: MIT
#include "quadcert/sim/closed_loop.h"

#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <map>

#include "quadcert/control/error_systems.h"
#include "quadcert/control/position_law.h"
#include "quadcert/model/plant.h"
#include "quadcert/scenario/scenario.h"

namespace qc {
namespace {

double error_norm(const SampleRecord& r) {
  double e2 = 0.0;
  for (int i = 0; i < 3; ++i) e2 += std::pow(r.state[kX + i] - r.ref_position_m[i], 2);
  return std::sqrt(e2);
}

// Hover at the reference with ψ^d = 0, no disturbance: τ = 0, u1 = g, φ^d = θ^d = 0, the ESO
// sees e1 = 0 and stays at zero, every rotor turns at sqrt(mg/(4 k_f)). Hover is an exact
// equilibrium of plant plus controller: after 10 s nothing has moved beyond rounding.
TEST(ClosedLoopTest, PaperExperimentSetUpHasTheSection52Values) {
  // Paper §5.2: x^d = 5 + 3 sin(0.1 t), y^d = 5 + 3 cos(0.1 t), ψ^d = 0, T = 0.002 s;
  // notes §3: z^d = 2 m, start at rest at (5, 8, 2) = (x^d(0), y^d(0), z^d), 70 s.
  const ClosedLoopSetup s = paper_experiment_setup();
  EXPECT_EQ(s.sample_period_s, 0.002);
  EXPECT_EQ(s.duration_s, 70.0);
  EXPECT_EQ(s.reference.x_center_m + s.reference.x_amplitude_m * 0.0, 5.0);  // x^d(0)
  EXPECT_EQ(s.reference.y_center_m + s.reference.y_amplitude_m * 1.0, 8.0);  // y^d(0)
  EXPECT_EQ(s.reference.angular_rate_rad_s, 0.1);
  EXPECT_EQ(s.initial.position_m, (std::array<double, 3>{5.0, 8.0, s.reference.z_m}));
  EXPECT_EQ(s.reference.z_m, 2.0);
  EXPECT_EQ(s.reference.yaw_mode, YawMode::kConstant);
  EXPECT_EQ(s.reference.yaw_rad, 0.0);
  EXPECT_EQ(paper_sim_setup(), ClosedLoopSetup{});
}

TEST(ClosedLoopTest, HoverIsAnExactEquilibrium) {
  ClosedLoopSetup s;
  s.duration_s = 10.0;
  s.reference.x_amplitude_m = 0.0;
  s.reference.y_amplitude_m = 0.0;
  s.reference.x_center_m = 1.0;
  s.reference.y_center_m = -2.0;
  s.reference.yaw_mode = YawMode::kConstant;
  s.initial.position_m = {1.0, -2.0, 5.0};
  const auto r = simulate(s);
  ASSERT_FALSE(r.diverged);
  const auto& last = r.log.back();
  for (int i = 0; i < kStateSize; ++i)
    EXPECT_NEAR(last.state[i], (i == kX ? 1.0 : i == kY ? -2.0 : i == kZ ? 5.0 : 0.0), 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(last.z2[i], 0.0, 1e-9);
    EXPECT_NEAR(last.f_true[i], 0.0, 1e-9);
  }
  EXPECT_EQ(r.metrics.rotor_saturation_fraction, 0.0);
}

// The true total disturbance is the plant's angular acceleration minus b0·u. With b0 = 1/I
// exact (roll) and no coupling (all rates zero at hover with a constant external torque d),
// f = d/I exactly; the ESO must converge to it.
TEST(ClosedLoopTest, TrueDisturbanceIsExternalTorqueOverInertiaAndEsoFindsIt) {
  ClosedLoopSetup s;
  s.duration_s = 3.0;
  s.reference.x_amplitude_m = 0.0;
  s.reference.y_amplitude_m = 0.0;
  s.reference.yaw_mode = YawMode::kConstant;
  s.initial.position_m = {0.0, 0.0, 5.0};
  s.disturbance.torque.constant_Nm = {0.002, 0.0, 0.0};  // f = 0.002/2e-3 = 1 rad/s²
  const auto r = simulate(s);
  ASSERT_FALSE(r.diverged);
  const auto& first = r.log.front();
  EXPECT_NEAR(first.f_true[0], 1.0, 1e-12);
  // After 3 s the vehicle has settled (it rolled slightly to hold position); the coupling
  // terms are products of small rates, so f stays within 1 % of d/I, and z2 tracks f.
  const auto& last = r.log.back();
  EXPECT_NEAR(last.f_true[0], 1.0, 1e-2);
  EXPECT_NEAR(last.z2[0], last.f_true[0], 1e-3);
}

// End-to-end run of paper-sim (§5.1, Table 1/2 gains, start at rest on the circle).
// Expectations from the linearisation of (9) (derivation in proofs/errata.md, finding F1):
// for small errors (9) is τ - ẍ^d = -k m x̃1 - l(m + n) x̃2, so the error obeys
// x̃'' + l(m+n) x̃' + k m x̃ = 0 with roots -0.2806 and -40.97 for Table 1 (x). After the
// initial transient the error decays as exp(-0.2806 t): e(9)/e(5) = exp(-4·0.2806) = 0.3256.
TEST(ClosedLoopTest, PaperSimDecaysAtTheSlowPoleOfTheLinearisedPositionLaw) {
  std::map<long, double> error_at;
  SimulationOptions o;
  o.keep_log = false;
  o.observer = [&](const SampleRecord& r) {
    const long ms = std::lround(r.t_s * 1000);
    if (ms % 1000 == 0) error_at[ms / 1000] = error_norm(r);
  };
  const auto r = simulate(ClosedLoopSetup{}, o);
  ASSERT_FALSE(r.diverged) << r.diverged_reason;
  const PositionAxisGains g = PositionGains{}.axis[0];
  const double b = g.l * (g.m + g.n), c = g.k * g.m;
  const double slow = (b - std::sqrt(b * b - 4 * c)) / 2;
  EXPECT_NEAR(slow, 0.2806, 1e-4);
  EXPECT_NEAR(error_at[9] / error_at[5], std::exp(-4 * slow), 0.1 * std::exp(-4 * slow));
  EXPECT_NEAR(error_at[13] / error_at[9], std::exp(-4 * slow), 0.1 * std::exp(-4 * slow));
  // No rotor saturates on this gentle circle, and the tilt stays far from the bound.
  EXPECT_EQ(r.metrics.rotor_saturation_fraction, 0.0);
  EXPECT_LT(r.metrics.max_tilt_deg, 45.0);
  // The ESO tracks the true disturbance (Figures 4c-6c): z2 - f is small against max |f|.
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(r.metrics.rms_eso_error_after_1s[i], 0.05 * r.metrics.max_abs_f[i] + 1e-6);
}

// The paper's claim "position error no more than 0.02 m after 3 s" fails for paper-sim, and the
// cause is the gains, not the attitude loop: the idealised error system (7)-(9) alone, started
// from the same initial error (x̃1 = 0, x̃2 = -ẋ^d(0) = -1 m/s), is still 0.03 m off at 3 s.
TEST(ClosedLoopTest, PaperClaimOfTwoCentimetresAfterThreeSecondsFailsFromRest) {
  const PositionAxisGains g = PositionGains{}.axis[0];
  // The error system (7)-(9) (control/error_systems.h) integrated by Odeint's RK4 to t = 3 s.
  std::array<double, 2> x{0.0, -1.0};
  boost::numeric::odeint::integrate_const(
      boost::numeric::odeint::runge_kutta4<std::array<double, 2>>{}, PositionErrorSystem<>{g}, x,
      0.0, 3.0, 1e-4);
  const double e1 = x[0];
  EXPECT_GT(std::abs(e1), 0.02);
  ClosedLoopSetup s;
  s.duration_s = 4.0;
  const auto r = simulate(s);
  EXPECT_GT(r.metrics.max_xy_axis_error_after_3s_m, std::abs(e1));
  // Started with the reference velocity instead (ẋ(0) = 1 m/s), the initial error is zero
  // and the claim holds with a wide margin.
  s.initial.velocity_m_s = {1.0, 0.0, 0.0};
  EXPECT_LT(simulate(s).metrics.max_xy_axis_error_after_3s_m, 0.02);
}

TEST(ClosedLoopTest, LeavingTheBoundsStopsTheRunAsDiverged) {
  ClosedLoopSetup s;
  s.initial.angle_rad = {0.5, 0.0, 0.0};
  s.bounds.max_tilt_deg = 10.0;
  const auto r = simulate(s);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.diverged_at_s, 0.0);
  EXPECT_NE(r.diverged_reason.find("tilt"), std::string::npos);
}

TEST(ClosedLoopTest, NonFiniteStateIsReportedAsDivergence) {
  // An absurd external torque (1e300 N·m) overflows the rates within a few samples; with every
  // bound opened, only the finiteness check can stop the run.
  ClosedLoopSetup s;
  s.disturbance.torque.constant_Nm = {1e300, 1e300, 0.0};
  s.bounds.max_position_error_m = 1e300;
  s.bounds.max_tilt_deg = 180.0;
  s.bounds.max_rate_rad_s = 1e300;
  s.bounds.max_observer_rate_rad_s = 1e300;
  s.bounds.max_observer_disturbance_rad_s2 = 1e300;
  s.bounds.max_torque_command_Nm = 1e300;
  s.duration_s = 5.0;
  const auto r = simulate(s);
  EXPECT_TRUE(r.diverged);
  EXPECT_NE(r.diverged_reason.find("not finite"), std::string::npos) << r.diverged_reason;
  EXPECT_NE(r.divergence.cause.find("not-finite"), std::string::npos) << r.divergence.cause;
  EXPECT_LT(r.simulated_s, 5.0);
}

// A scenario with every bound opened except the observer's, and the observer's z1 of `axis`
// bounded by `bound` [rad/s].
Scenario observer_bounded(Scenario s, double bound) {
  s.bounds.max_position_error_m = 1e300;
  s.bounds.max_tilt_deg = 180.0;
  s.bounds.max_rate_rad_s = 1e300;
  s.bounds.max_observer_rate_rad_s = bound;
  s.bounds.max_observer_disturbance_rad_s2 = 1e300;
  s.bounds.max_torque_command_Nm = 1e300;
  s.duration_s = 2.0;
  return s;
}

// paper-experiment: T = 2 ms, Table 2 gains, T·β1 = 2.8 > 2 on roll and pitch. With the ESO's
// z2 cancelled by the command (20) (b0·u = α1·fal(v - z1) - z2), the forward-Euler update of
// (16) is z1[k+1] = (1 - T·β1)·z1[k] + T·(α1·fal(v - z1[k]) + β1·x1[k]). Once |z1| is far
// beyond |v|, |x1| and the fal breakpoints, the fal term grows like |z1|^σ1 (σ1 = 0.5) and the
// linear term of (16) alone sets the growth: |z1| is multiplied by |1 - T·β1| = 1.8 per sample.
// Hence the first samples k1, k2 at which |z1| exceeds bounds B1 < B2 differ by
// ln(B2/B1)/ln|1 - T·β1| samples (up to one sample of rounding of each crossing).
TEST(ClosedLoopTest, ObserverDivergenceIsDetectedAtTheGrowthRateOfTheEulerEso) {
  const Scenario base = paper_experiment_scenario();
  const double T = base.sample_period_s;
  const double beta1 = base.adrc[kRoll].eso.beta1;
  ASSERT_GT(T * beta1, 2.0);
  const double growth = std::abs(1.0 - T * beta1);
  const double b1 = 1e4, b2 = 1e10;
  const auto r1 = simulate(observer_bounded(base, b1));
  const auto r2 = simulate(observer_bounded(base, b2));
  ASSERT_TRUE(r1.diverged && r2.diverged);
  for (const auto* r : {&r1, &r2}) {
    EXPECT_EQ(r->divergence.cause, "observer-rate") << r->diverged_reason;
    EXPECT_EQ(r->divergence.axis, kRoll);  // roll's β1 is the largest
    // The sample at which the run stopped is logged (whatever the decimation) and is the one
    // that exceeded the bound.
    ASSERT_FALSE(r->log.empty());
    EXPECT_EQ(r->log.back().t_s, r->diverged_at_s);
    EXPECT_GT(std::abs(r->log.back().z1[kRoll]), r->divergence.bound);
    EXPECT_EQ(r->stopped_at_sample, std::lround(r->diverged_at_s / T));
  }
  const double predicted = std::log(b2 / b1) / std::log(growth);  // 23.5 samples
  const double measured = double(r2.stopped_at_sample - r1.stopped_at_sample);
  EXPECT_NEAR(measured, predicted, 1.0) << "predicted " << predicted;
}

// With the default bounds the observer is the first cause on paper-experiment: it blows up
// long before the plant leaves its bounds (which is what the run reports when the observer is
// not watched).
TEST(ClosedLoopTest, PaperExperimentStopsOnTheObserverBeforeThePlantLeavesItsBounds) {
  Scenario watched = paper_experiment_scenario();
  watched.duration_s = 10.0;
  Scenario plant_only = watched;
  plant_only.bounds.max_observer_rate_rad_s = 1e300;
  plant_only.bounds.max_observer_disturbance_rad_s2 = 1e300;
  plant_only.bounds.max_torque_command_Nm = 1e300;
  const auto a = simulate(watched);
  const auto b = simulate(plant_only);
  ASSERT_TRUE(a.diverged && b.diverged);
  EXPECT_EQ(a.divergence.cause.rfind("observer", 0), 0u) << a.diverged_reason;
  EXPECT_TRUE(b.divergence.cause == "tilt" || b.divergence.cause == "rate" ||
              b.divergence.cause == "position-error" || b.divergence.cause == "plant-not-finite")
      << b.diverged_reason;
  EXPECT_LT(a.diverged_at_s, b.diverged_at_s);
}

// The same loop at T = 1 ms (T·β1 = 1.4 < 2) stays inside every bound.
TEST(ClosedLoopTest, AtOneMillisecondTheObserverStaysInsideItsBounds) {
  Scenario s = paper_experiment_scenario();
  s.sample_period_s = 1e-3;
  s.duration_s = 5.0;
  const auto r = simulate(s);
  EXPECT_FALSE(r.diverged) << r.diverged_reason;
  EXPECT_EQ(r.stopped_at_sample, -1);
}

TEST(ClosedLoopTest, CheckDivergenceOrdersPlantBeforeObserverBeforeTorque) {
  DivergenceBounds b;
  SampleRecord r;
  r.state[kZ] = 5.0;
  r.ref_position_m = {0.0, 0.0, 5.0};
  EXPECT_TRUE(check_divergence(b, r, true).cause.empty());
  r.torque_cmd_Nm[kYaw] = 2.0 * b.max_torque_command_Nm;
  EXPECT_EQ(check_divergence(b, r, true).cause, "torque-command");
  r.z2[kPitch] = -2.0 * b.max_observer_disturbance_rad_s2;
  const Divergence d = check_divergence(b, r, true);
  EXPECT_EQ(d.cause, "observer-disturbance");
  EXPECT_EQ(d.axis, kPitch);
  EXPECT_EQ(d.bound, b.max_observer_disturbance_rad_s2);
  EXPECT_EQ(check_divergence(b, r, false).cause, "torque-command");  // PID: no observer
  r.z1[kRoll] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_divergence(b, r, true).cause, "observer-not-finite");
  r.state[kPhiDot] = 2.0 * b.max_rate_rad_s;
  EXPECT_EQ(check_divergence(b, r, true).cause, "rate");
}

// The position error is set by the position law (9): after the initial transient it decays at
// the slow pole λ of the linearised law (above) whichever inner loop flies the attitude, and
// the PID rate loop is tuned to the ADRC's rise time (control/attitude.h). So the PID's RMS
// error over [10 s, 20 s] is (a) below its error at 3 s times exp(-7λ), the decay envelope
// from 3 s to 10 s (the RMS over a decaying tail is below its start), and (b) within 20 % of
// the ADRC's on the same run. A 10x regression of either loop fails both.
TEST(ClosedLoopTest, PidBaselineFliesTheSameCircle) {
  ClosedLoopSetup s;
  s.duration_s = 20.0;
  const auto adrc = simulate(s);
  s.controller = AttitudeControllerKind::kPid;
  const auto r = simulate(s);
  ASSERT_FALSE(r.diverged) << r.diverged_reason;
  ASSERT_FALSE(adrc.diverged) << adrc.diverged_reason;
  EXPECT_TRUE(std::isnan(r.log.back().z2[0]));
  const PositionAxisGains g = PositionGains{}.axis[0];
  const double b = g.l * (g.m + g.n), c = g.k * g.m;
  const double slow = (b - std::sqrt(b * b - 4 * c)) / 2;
  EXPECT_LT(r.metrics.rms_position_error_after_10s_m,
            r.metrics.position_error_at_3s_m * std::exp(-7.0 * slow));
  EXPECT_NEAR(
      r.metrics.rms_position_error_after_10s_m / adrc.metrics.rms_position_error_after_10s_m, 1.0,
      0.2);
}

TEST(ClosedLoopTest, InvalidScenarioIsRejectedBeforeRunning) {
  ClosedLoopSetup s;
  s.sample_period_s = 0.0;
  EXPECT_THROW(simulate(s), std::invalid_argument);
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// The position law (9) has no integral action. With the plant mass s times the controller's
// nominal mass, hover needs τ3 = (s - 1)·g (F = m_nom·u1 must carry s·m_nom·g), and at rest (9)
// gives τ3 = -m3·atan(k3·z̃): the altitude settles at z̃ = -tan((s - 1)·g/m3)/k3, for ADRC and
// PID alike (the attitude loop cannot help). s = 1.2, Table-1-form z gains: z̃ = -0.17994 m.
TEST(ClosedLoopTest, MassMismatchGivesTheSteadyAltitudeOffsetOfTheArctanLaw) {
  for (auto kind : {AttitudeControllerKind::kAdrc, AttitudeControllerKind::kPid}) {
    ClosedLoopSetup s;
    s.controller = kind;
    s.duration_s = 40.0;
    s.reference.x_amplitude_m = 0.0;
    s.reference.y_amplitude_m = 0.0;
    s.reference.yaw_mode = YawMode::kConstant;
    s.initial.position_m = {0.0, 0.0, 5.0};
    s.disturbance.mismatch.mass_scale = 1.2;
    const auto r = simulate(s);
    ASSERT_FALSE(r.diverged) << r.diverged_reason;
    const auto& gz = s.position.axis[2];
    const double expected = -std::tan(0.2 * s.vehicle.gravity_m_s2 / gz.m) / gz.k;
    EXPECT_NEAR(expected, -0.17994, 1e-5);
    const auto& last = r.log.back();
    EXPECT_NEAR(last.state[kZ] - last.ref_position_m[2], expected, 1e-3) << to_string(kind);
  }
}

}  // namespace
}  // namespace qc
