// SPDX-License-Identifier: MIT
#include "quadcert/model/plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadcert/core/autodiff.h"

namespace qc {
namespace {

PlantState<double> generic_state() {
  return {0.3, -1.0, 2.0, 0.5, -0.2, 0.1, 0.2, -0.15, 0.7, 0.4, -0.3, 0.25};
}

PlantInput<double> generic_input() {
  PlantInput<double> in;
  in.wrench = {5.2, {0.01, -0.02, 0.003}};
  in.gyro_speed_rad_s = 37.0;
  in.force_N = {0.1, -0.2, 0.05};
  in.torque_Nm = {0.001, 0.0, -0.002};
  return in;
}

TEST(PlantTest, HoverIsAnEquilibrium) {
  const VehicleParams p{};
  PlantState<double> s{};
  s[kZ] = 5.0;
  PlantInput<double> in;
  in.wrench.thrust_N = p.mass_kg * p.gravity_m_s2;
  PlantState<double> ds{};
  plant_rhs(p, s, in, ds);
  for (double v : ds) EXPECT_NEAR(v, 0.0, 1e-15);
}

TEST(PlantTest, EveryOutputIsWrittenAndFinite) {
  PlantState<double> ds;
  ds.fill(std::numeric_limits<double>::quiet_NaN());
  plant_rhs(VehicleParams{}, generic_state(), generic_input(), ds);
  for (double v : ds) EXPECT_TRUE(std::isfinite(v));
}

TEST(PlantTest, TranslationFollowsEquations1To3) {
  // With φ = θ = 0 and ψ arbitrary, (1)-(3) give ẍ = ÿ = 0, z̈ = u1 - g; with θ = π/2 and
  // φ = ψ = 0, ẍ = u1.
  const VehicleParams p{};
  PlantState<double> s{};
  s[kPsi] = 1.0;
  PlantInput<double> in;
  in.wrench.thrust_N = 2.0;
  PlantState<double> ds{};
  plant_rhs(p, s, in, ds);
  EXPECT_NEAR(ds[kVx], 0.0, 1e-15);
  EXPECT_NEAR(ds[kVz], 2.0 / p.mass_kg - p.gravity_m_s2, 1e-15);
  s = {};
  s[kTheta] = kPi / 2.0;
  plant_rhs(p, s, in, ds);
  EXPECT_NEAR(ds[kVx], 2.0 / p.mass_kg, 1e-14);
}

TEST(PlantTest, GyroscopicTermsFollowEquations4To6) {
  const VehicleParams p{};
  const auto s = generic_state();
  PlantInput<double> in;
  in.gyro_speed_rad_s = 37.0;
  PlantState<double> ds{};
  plant_rhs(p, s, in, ds);
  const double ix = 2e-3, iy = 2e-3, iz = 3.5e-3, ir = 2.5e-5;
  EXPECT_NEAR(ds[kPhiDot], (-ir * s[kThetaDot] * 37.0 + s[kThetaDot] * s[kPsiDot] * (iy - iz)) / ix,
              1e-12);
  EXPECT_NEAR(ds[kThetaDot], (ir * s[kPhiDot] * 37.0 + s[kPhiDot] * s[kPsiDot] * (iz - ix)) / iy,
              1e-12);
  EXPECT_NEAR(ds[kPsiDot], s[kPhiDot] * s[kThetaDot] * (ix - iy) / iz, 1e-12);
}

// The same templated right-hand side on an AD scalar: the Jacobian column with respect to the
// state matches central finite differences of the double version.
TEST(PlantTest, AutoDiffJacobianMatchesFiniteDifferences) {
  const VehicleParams p{};
  const auto s0 = generic_state();
  const auto in0 = generic_input();
  PlantState<AutoDiff> s;
  for (int i = 0; i < kStateSize; ++i) s[i] = make_variable(s0[i], kStateSize, i);
  PlantInput<AutoDiff> in;
  in.wrench.thrust_N = AutoDiff(in0.wrench.thrust_N, Eigen::VectorXd::Zero(kStateSize));
  for (int i = 0; i < 3; ++i) {
    in.wrench.torque_Nm[i] = AutoDiff(in0.wrench.torque_Nm[i], Eigen::VectorXd::Zero(kStateSize));
    in.force_N[i] = AutoDiff(in0.force_N[i], Eigen::VectorXd::Zero(kStateSize));
    in.torque_Nm[i] = AutoDiff(in0.torque_Nm[i], Eigen::VectorXd::Zero(kStateSize));
  }
  in.gyro_speed_rad_s = AutoDiff(in0.gyro_speed_rad_s, Eigen::VectorXd::Zero(kStateSize));
  PlantState<AutoDiff> ds;
  plant_rhs(p, s, in, ds);
  const double h = 1e-6;
  for (int j = 0; j < kStateSize; ++j) {
    auto sp = s0, sm = s0;
    sp[j] += h;
    sm[j] -= h;
    PlantState<double> dp{}, dm{};
    plant_rhs(p, sp, in0, dp);
    plant_rhs(p, sm, in0, dm);
    for (int i = 0; i < kStateSize; ++i) {
      const double fd = (dp[i] - dm[i]) / (2 * h);
      EXPECT_NEAR(ds[i].derivatives()[j], fd, 1e-6 * (1.0 + std::abs(fd))) << i << "," << j;
    }
  }
}

// A partially seeded state: the angles φ, θ and the rates are variables (5 of them), the
// positions, velocities and ψ are constants with empty derivative vectors, and every input is
// a plain constant (empty too). Constants mix with variables in every operation of (1)-(6):
// the derivatives match central finite differences, and are exactly 0 for an output that
// depends on no variable.
TEST(PlantTest, PartiallySeededStateWithConstantInputsMatchesFiniteDifferences) {
  const VehicleParams p{};
  const auto s0 = generic_state();
  const auto in0 = generic_input();
  const std::array<int, 5> seeded{kPhi, kTheta, kPhiDot, kThetaDot, kPsiDot};
  PlantState<AutoDiff> s;
  for (int i = 0; i < kStateSize; ++i) s[i] = AutoDiff(s0[i]);
  for (int k = 0; k < 5; ++k) s[seeded[k]] = make_variable(s0[seeded[k]], 5, k);
  PlantInput<AutoDiff> in;
  in.wrench.thrust_N = in0.wrench.thrust_N;
  for (int i = 0; i < 3; ++i) {
    in.wrench.torque_Nm[i] = in0.wrench.torque_Nm[i];
    in.force_N[i] = in0.force_N[i];
    in.torque_Nm[i] = in0.torque_Nm[i];
  }
  in.gyro_speed_rad_s = in0.gyro_speed_rad_s;
  PlantState<AutoDiff> ds;
  plant_rhs(p, s, in, ds);
  const double h = 1e-6;
  for (int k = 0; k < 5; ++k) {
    auto sp = s0, sm = s0;
    sp[seeded[k]] += h;
    sm[seeded[k]] -= h;
    PlantState<double> dp{}, dm{};
    plant_rhs(p, sp, in0, dp);
    plant_rhs(p, sm, in0, dm);
    for (int i = 0; i < kStateSize; ++i) {
      const double fd = (dp[i] - dm[i]) / (2 * h);
      EXPECT_NEAR(ds[i].derivative(k), fd, 1e-6 * (1.0 + std::abs(fd))) << i << "," << k;
    }
  }
  // x' = v_x, y' = v_y, z' = v_z depend on constants only; ψ' = ψ̇ is the 5th variable.
  EXPECT_TRUE(ds[kX].is_constant());
  EXPECT_TRUE(ds[kZ].is_constant());
  EXPECT_EQ(ds[kPsi].derivative(4), 1.0);
  EXPECT_EQ(ds[kPsi].derivative(0), 0.0);
}

}  // namespace
}  // namespace qc
