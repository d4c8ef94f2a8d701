// SPDX-License-Identifier: MIT
#include "quadcert/estimators/discrete_stability.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

EstimatorOptions nonlinear_roll(double t) {
  EstimatorOptions o;  // defaults: Table 2 roll β1 = 1400, β2 = 2.9e4, δ1 = 0.01, α = 0.5
  o.kind = EstimatorKind::kNonlinearEuler;
  o.sample_period_s = t;
  return o;
}

TEST(DiscreteStabilityTest, PaperRollGainsAtOneMillisecondHandComputed) {
  // k2 = β2·δ1^(α-1) = 2.9e4 / 0.1 = 2.9e5. a = Tβ1 = 1.4, b = T²k2 = 0.29.
  // M = [[1 - a, T], [-T k2, 1]]: trace 2 - a = 0.6, det 1 - a + b = -0.11.
  // λ = 0.3 ± sqrt(0.09 + 0.11) = 0.3 ± 0.447214: 0.747214 and -0.147214.
  const auto s = linearised_error_map(nonlinear_roll(0.001));
  ASSERT_TRUE(s.defined);
  EXPECT_NEAR(s.k2_effective, 2.9e5, 1e-6);
  EXPECT_NEAR(s.eigenvalues[0].real(), 0.3 + std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(s.eigenvalues[1].real(), 0.3 - std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(s.spectral_radius, 0.3 + std::sqrt(0.2), 1e-12);
  EXPECT_TRUE(s.stable);
}

TEST(DiscreteStabilityTest, PaperRollGainsAtTwoMillisecondsAreUnstable) {
  // a = 2.8, b = 4e-6·2.9e5 = 1.16: trace -0.8, det -0.64,
  // λ = -0.4 ± sqrt(0.16 + 0.64) = -0.4 ± 0.894427: -1.294427 and 0.494427 (|λ| > 1).
  const auto s = linearised_error_map(nonlinear_roll(0.002));
  EXPECT_NEAR(s.eigenvalues[0].real(), -0.4 - std::sqrt(0.8), 1e-12);
  EXPECT_NEAR(s.eigenvalues[1].real(), -0.4 + std::sqrt(0.8), 1e-12);
  EXPECT_FALSE(s.stable);
}

TEST(DiscreteStabilityTest, ForwardEulerStabilityMatchesJuryConditions) {
  // λ² - (2 - a)λ + (1 - a + b) is Schur stable iff b > 0, b < a and 2a - b < 4.
  for (double a = 0.05; a < 3.0; a += 0.1) {
    for (double b = 0.02; b < 3.0; b += 0.1) {
      EstimatorOptions o = nonlinear_roll(0.001);
      o.nonlinear.delta1 = 1.0;  // k2 = β2
      o.nonlinear.beta1 = a / o.sample_period_s;
      o.nonlinear.beta2 = b / (o.sample_period_s * o.sample_period_s);
      const bool jury = b < a && 2.0 * a - b < 4.0;
      constexpr double kMargin = 1e-9;  // skip points on the boundary itself
      if (std::abs(b - a) < kMargin || std::abs(2.0 * a - b - 4.0) < kMargin) continue;
      EXPECT_EQ(linearised_error_map(o).stable, jury) << "a = " << a << ", b = " << b;
    }
  }
}

TEST(DiscreteStabilityTest, LinearEsoEigenvaluesAreTheMappedPoles) {
  // Linear ESO: A has the double eigenvalue -ω0. Forward Euler: 1 - ω0T (double);
  // ZOH: e^(-ω0 T) (double); Heun of the nonlinear form with δ1 = 1 and β2 = ω0²,
  // β1 = 2ω0: 1 - ω0T + (ω0T)²/2.
  constexpr double kW = 700.0;
  constexpr double kT = 0.002;
  EstimatorOptions o;
  o.sample_period_s = kT;
  o.linear.omega0_rad_s = kW;
  o.kind = EstimatorKind::kLinearEuler;
  auto s = linearised_error_map(o);
  EXPECT_NEAR(s.eigenvalues[0].real(), 1.0 - kW * kT, 1e-6);
  EXPECT_NEAR(s.spectral_radius, std::abs(1.0 - kW * kT), 1e-6);
  o.kind = EstimatorKind::kLinearZoh;
  s = linearised_error_map(o);
  EXPECT_NEAR(s.spectral_radius, std::exp(-kW * kT), 1e-6);
  o.kind = EstimatorKind::kNonlinearHeun;
  o.nonlinear.delta1 = 1.0;
  o.nonlinear.beta1 = 2.0 * kW;
  o.nonlinear.beta2 = kW * kW;
  s = linearised_error_map(o);
  const double z = -kW * kT;
  EXPECT_NEAR(s.spectral_radius, std::abs(1.0 + z + 0.5 * z * z), 1e-6);
}

TEST(DiscreteStabilityTest, EigenvaluesOfARotationAreImaginary) {
  const auto e = eigenvalues_2x2({{{0.0, -1.0}, {1.0, 0.0}}});
  EXPECT_NEAR(std::abs(e[0].imag()), 1.0, 1e-15);
  EXPECT_NEAR(e[0].real(), 0.0, 1e-15);
  EXPECT_NEAR(e[1].imag(), -e[0].imag(), 1e-15);
}

TEST(DiscreteStabilityTest, ZeroDelta1HasNoLinearRegion) {
  EstimatorOptions o = nonlinear_roll(0.001);
  o.nonlinear.delta1 = 0.0;
  EXPECT_FALSE(linearised_error_map(o).defined);
}

}  // namespace
}  // namespace qc
