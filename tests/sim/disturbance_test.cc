// SPDX-License-Identifier: MIT
#include "quadcert/sim/disturbance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quadcert/core/scalar.h"

namespace qc {
namespace {

TEST(DisturbanceTest, NoneConfiguredMeansZeroForceTorqueAndNoise) {
  DisturbanceModel d(DisturbanceParams{}, 1e-3);
  d.advance_to_sample();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(d.force_N(1.234)[i], 0.0);
    EXPECT_EQ(d.torque_Nm(1.234)[i], 0.0);
    EXPECT_EQ(d.angle_noise_rad()[i], 0.0);
  }
  EXPECT_TRUE(DisturbanceParams{}.none());
}

TEST(DisturbanceTest, OneMinusCosineGustPeaksAtMidDuration) {
  DisturbanceParams p{};
  p.force.gust_amplitude_N = {0.4, 0.0, 0.0};
  p.force.gust_start_s = 2.0;
  p.force.gust_duration_s = 1.0;
  DisturbanceModel d(p, 1e-3);
  EXPECT_EQ(d.force_N(1.99)[0], 0.0);
  EXPECT_NEAR(d.force_N(2.5)[0], 0.4, 1e-15);
  EXPECT_NEAR(d.force_N(2.25)[0], 0.2, 1e-15);
  EXPECT_EQ(d.force_N(3.01)[0], 0.0);
}

TEST(DisturbanceTest, SinusoidAndConstantAdd) {
  DisturbanceParams p{};
  p.force.constant_N = {0.0, 0.1, 0.0};
  p.force.sine_amplitude_N = {0.0, 0.2, 0.0};
  p.force.sine_frequency_hz = 0.5;
  DisturbanceModel d(p, 1e-3);
  EXPECT_NEAR(d.force_N(0.5)[1], 0.1 + 0.2 * std::sin(kPi / 2.0), 1e-15);
}

// The turbulence is a stationary Gauss-Markov process: variance σ² and lag-k autocorrelation
// a^k with a = exp(-T/τ). With N = 2e5 samples and τ/T = 100, the effective number of
// independent samples is about N·(1-a)/(1+a) ≈ 1000, so the sample variance is within ~5 %
// (3σ of its estimator ≈ 3·sqrt(2/1000) ≈ 13 %: the tolerance below is 15 %).
TEST(DisturbanceTest, TurbulenceHasTheDrydenVarianceAndCorrelation) {
  DisturbanceParams p{};
  p.force.turbulence_intensity_N = {0.3, 0.0, 0.0};
  p.force.turbulence_correlation_time_s = 0.1;
  p.seed = 42;
  const double T = 1e-3;
  DisturbanceModel d(p, T);
  const int n = 200000;
  std::vector<double> w(n);
  for (int k = 0; k < n; ++k) {
    d.advance_to_sample();
    w[k] = d.force_N(k * T)[0];
  }
  double mean = 0, var = 0, lag = 0;
  for (double v : w) mean += v / n;
  for (int k = 0; k < n; ++k) var += (w[k] - mean) * (w[k] - mean) / n;
  const int kLag = 100;  // = τ/T, expected correlation exp(-1)
  for (int k = 0; k + kLag < n; ++k) lag += (w[k] - mean) * (w[k + kLag] - mean) / (n - kLag);
  EXPECT_NEAR(var, 0.09, 0.15 * 0.09);
  EXPECT_NEAR(lag / var, std::exp(-1.0), 0.1);
}

TEST(DisturbanceTest, SameSeedSameSignalsDifferentSeedDifferent) {
  DisturbanceParams p{};
  p.noise.angle_std_rad = {0.01, 0.01, 0.01};
  DisturbanceModel a(p, 1e-3), b(p, 1e-3);
  p.seed = 2;
  DisturbanceModel c(p, 1e-3);
  a.advance_to_sample();
  b.advance_to_sample();
  c.advance_to_sample();
  EXPECT_EQ(a.angle_noise_rad()[0], b.angle_noise_rad()[0]);
  EXPECT_NE(a.angle_noise_rad()[0], c.angle_noise_rad()[0]);
}

TEST(DisturbanceTest, InvalidParametersNameTheKey) {
  DisturbanceParams p{};
  p.mismatch.mass_scale = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance.mismatch.mass_scale"), std::string::npos);
  }
}

}  // namespace
}  // namespace qc
