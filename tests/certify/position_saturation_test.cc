// SPDX-License-Identifier: MIT
#include "quadcert/certify/position_saturation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/certify/region.h"
#include "quadcert/control/position_law.h"
#include "quadcert/control/target_angles.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

constexpr double kG = 9.81;

/// Inputs in the condition's order: m, n of x, y, z; g; limit [deg]; A_xy; A_z.
std::vector<double> inputs(double mz, double nz, double limit_deg, double a_xy = 0.2,
                           double a_z = 0.0) {
  return {5.0, 0.5, 5.0, 0.5, mz, nz, kG, limit_deg, a_xy, a_z};
}

/// Closed form of the header's derivation: inf(τ3 + g) = g - (m_z + n_z)π/2 - A_z and, when it
/// is > 0, the largest tilt atan(sqrt(S1² + S2²)/inf(τ3 + g)) with S_i = (m_i + n_i)π/2 + A_xy.
double analytic_thrust_margin(double mz, double nz, double a_z = 0.0) {
  return kG - (mz + nz) * M_PI / 2.0 - a_z;
}
double analytic_max_tilt_deg(double mz, double nz, double a_xy = 0.2) {
  const double s = (5.0 + 0.5) * M_PI / 2.0 + a_xy;
  const double v = analytic_thrust_margin(mz, nz);
  return std::atan2(std::sqrt(2.0) * s, v) * 180.0 / M_PI;
}

TEST(PositionSaturationTest, MarginsAtThePapersGainsMatchTheClosedForm) {
  const auto c = make_position_saturation_condition();
  const auto m = c->evaluate(inputs(5.0, 0.5, 60.0));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0], analytic_thrust_margin(5.0, 0.5), 1e-12);
  const double cos_sup = std::cos(analytic_max_tilt_deg(5.0, 0.5) * M_PI / 180.0);
  EXPECT_NEAR(m[1], cos_sup - std::cos(60.0 * M_PI / 180.0), 1e-12);
  // The enclosures at the point contain the double values.
  const std::vector<double> p = inputs(5.0, 0.5, 60.0);
  const auto e = c->evaluate(std::vector<Interval>(p.begin(), p.end()));
  EXPECT_TRUE(e[0].contains(m[0]));
  EXPECT_TRUE(e[1].contains(m[1]));
}

TEST(PositionSaturationTest, NoSampledStateExceedsTheBoundAndLargeErrorsApproachIt) {
  // Every state's command from the one law and (11)-(12): τ3 + g above its infimum and the tilt
  // below its supremum; far-saturated states come within 1e-3 of both.
  const double mz = 5.0, nz = 0.5, a_xy = 0.2;
  const double inf_v = analytic_thrust_margin(mz, nz);
  const double sup_tilt = analytic_max_tilt_deg(mz, nz, a_xy);
  PositionAxisGains x{5.0, 0.5, 2.3, 7.5}, y{5.0, 0.5, 2.3, 7.6}, z{mz, nz, 2.3, 7.5};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> err(-1e3, 1e3), acc(-a_xy, a_xy), yaw(-M_PI, M_PI);
  double closest_tilt = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double t1 = position_virtual_control(x, err(rng), err(rng), acc(rng));
    const double t2 = position_virtual_control(y, err(rng), err(rng), acc(rng));
    const double t3 = position_virtual_control(z, err(rng), err(rng), 0.0);
    EXPECT_GT(t3 + kG, inf_v);
    const auto t = target_attitude(t1, t2, t3, yaw(rng), kG, TargetAngleForm::kExact);
    const double tilt = std::acos(std::cos(t.roll_rad) * std::cos(t.pitch_rad)) * 180.0 / M_PI;
    EXPECT_LT(tilt, sup_tilt + 1e-9);
    closest_tilt = std::max(closest_tilt, tilt);
  }
  const double big = 1e9;
  const double t1 = position_virtual_control(x, -big, -big, a_xy);
  const double t2 = position_virtual_control(y, -big, -big, a_xy);
  const double t3 = position_virtual_control(z, big, big, 0.0);
  const auto t = target_attitude(t1, t2, t3, 0.3, kG, TargetAngleForm::kExact);
  EXPECT_NEAR(t3 + kG, inf_v, 1e-3);
  EXPECT_NEAR(std::acos(std::cos(t.roll_rad) * std::cos(t.pitch_rad)) * 180.0 / M_PI, sup_tilt,
              1e-3);
  EXPECT_LT(closest_tilt, sup_tilt);
}

TEST(PositionSaturationTest, CertifiedBoxesSatisfyTheClosedFormAndFalsifiedOnesViolateIt) {
  const auto c = make_position_saturation_condition();
  RegionOptions o;
  o.parameters = {{"position.z.m", "", 0.0, 8.0}, {"position.z.n", "", 0.0, 2.0}};
  o.fixed = {{"position.x.m", 5.0},
             {"position.x.n", 0.5},
             {"position.y.m", 5.0},
             {"position.y.n", 0.5},
             {"vehicle.gravity_m_s2", kG}};
  for (const auto& [k, v] : position_saturation_defaults()) o.fixed[k] = v;
  o.fixed[kPositionSaturationMaxTiltKey] = 80.0;
  o.max_depth = 16;
  o.min_relative_width = 1.0 / 64.0;
  const RegionResult r = certify_region(*c, o);
  int certified = 0, falsified = 0;
  for (const auto& leaf : r.leaves) {
    // Both margins decrease in m_z + n_z: the worst corner is (hi, hi), the best (lo, lo).
    const double worst_sum = leaf.box[0].hi() + leaf.box[1].hi();
    const double best_sum = leaf.box[0].lo() + leaf.box[1].lo();
    const auto holds = [](double sum) {
      return analytic_thrust_margin(sum, 0.0) > 0.0 && analytic_max_tilt_deg(sum, 0.0) < 80.0;
    };
    if (leaf.decision.verdict == Verdict::kCertified) {
      ++certified;
      EXPECT_TRUE(holds(worst_sum)) << worst_sum;
    } else if (leaf.decision.verdict == Verdict::kFalsified) {
      ++falsified;
      EXPECT_FALSE(holds(best_sum)) << best_sum;
    }
  }
  EXPECT_GT(certified, 0);
  EXPECT_GT(falsified, 0);
  // The boundary m_z + n_z = s* (tilt = 80°) is a line: the undecided band is thin.
  EXPECT_LT(r.undecided_fraction, 0.05);
}

TEST(PositionSaturationTest, ThePapersGainsAreFullyActuatedButCommandTiltsNearNinetyDegrees) {
  const auto c = make_position_saturation_condition();
  const double sup = analytic_max_tilt_deg(5.0, 0.5);
  EXPECT_EQ(point_verdict(*c, inputs(5.0, 0.5, 90.0)), Verdict::kCertified);
  EXPECT_EQ(point_verdict(*c, inputs(5.0, 0.5, sup + 0.01)), Verdict::kCertified);
  EXPECT_EQ(point_verdict(*c, inputs(5.0, 0.5, sup - 0.01)), Verdict::kFalsified);
  // z gains with (m + n)π/2 > g: τ3 + g can be negative, so nothing is certified.
  EXPECT_EQ(point_verdict(*c, inputs(6.0, 0.5, 90.0)), Verdict::kFalsified);
}

TEST(PositionSaturationTest, ValuesOutsideTheDomainAreRejectedWithTheirKey) {
  const auto c = make_position_saturation_condition();
  const auto check = [&](std::vector<double> v) {
    c->check_values(std::vector<Interval>(v.begin(), v.end()));
  };
  EXPECT_NO_THROW(check(inputs(5.0, 0.5, 90.0)));
  for (const double limit : {0.0, -5.0, 95.0}) {
    try {
      check(inputs(5.0, 0.5, limit));
      ADD_FAILURE() << limit;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(kPositionSaturationMaxTiltKey), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("(0, 90]"), std::string::npos);
    }
  }
  EXPECT_THROW(check(inputs(5.0, 0.5, 60.0, -1.0)), InvalidInput);
  EXPECT_THROW(check(inputs(-1.0, 0.5, 60.0)), InvalidInput);
}

}  // namespace
}  // namespace qc
