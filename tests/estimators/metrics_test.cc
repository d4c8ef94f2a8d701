// SPDX-License-Identifier: MIT
#include "quadcert/estimators/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace qc {
namespace {

std::vector<double> times(std::size_t n, double t) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<double>(k) * t;
  return v;
}

TEST(MetricsTest, ConvergenceTimeIsWhenTheSeriesEntersTheBandForGood) {
  // GIVEN an error of 1 until sample 300 (it leaves the band once more at sample 200),
  // then 0.01; band 0.1. THEN the convergence time is t[300] = 0.3 s.
  const auto t = times(1000, 0.001);
  std::vector<double> e(1000, 0.01);
  for (int k = 0; k < 300; ++k) e[k] = (k == 150) ? 0.0 : 1.0;
  EXPECT_DOUBLE_EQ(convergence_time(t, e, 0.1, 0.05), t[300]);
  e[999] = 1.0;  // leaves the band at the end: not converged
  EXPECT_TRUE(std::isnan(convergence_time(t, e, 0.1, 0.05)));
  e[999] = 0.01;
  for (int k = 0; k < 980; ++k) e[k] = 1.0;  // only 19 ms inside at the end < 50 ms
  EXPECT_TRUE(std::isnan(convergence_time(t, e, 0.1, 0.05)));
}

TEST(MetricsTest, PeakAndSteadyRmsOfAHandMadeSeries) {
  // f = 0, z2: -1, 3, -2, then 0.05 forever. Band 0.1: converged at sample 3, peak 3,
  // peak ratio 3/|-1| = 3, steady RMS over the last half = 0.05.
  MetricOptions o;
  o.settle_window_s = 0.0;
  const auto t = times(100, 0.001);
  std::vector<double> f(100, 0.0);
  std::vector<double> z2(100, 0.05);
  z2[0] = -1.0;
  z2[1] = 3.0;
  z2[2] = -2.0;
  const auto m = compute_metrics(t, f, z2, o);
  EXPECT_FALSE(m.diverged);
  EXPECT_DOUBLE_EQ(m.convergence_time_abs_s, t[3]);
  EXPECT_DOUBLE_EQ(m.peak_error, 3.0);
  EXPECT_DOUBLE_EQ(m.peak_ratio, 3.0);
  EXPECT_NEAR(m.steady_rms_error, 0.05, 1e-15);
  EXPECT_TRUE(std::isnan(m.noise_gain));
  EXPECT_TRUE(std::isnan(m.convergence_time_rel_s));  // max|f| = 0: no relative band
}

TEST(MetricsTest, NoiseGainOfAnIdentityEstimatorIsOne) {
  // An identity "estimator" z2 = y: z2_noisy - z2_clean is the noise itself.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 0.01);
  std::vector<double> clean(2000);
  std::vector<double> noise(2000);
  std::vector<double> noisy(2000);
  for (std::size_t k = 0; k < clean.size(); ++k) {
    clean[k] = std::sin(0.01 * static_cast<double>(k));
    noise[k] = normal(rng);
    noisy[k] = clean[k] + noise[k];
  }
  EXPECT_NEAR(noise_gain(noisy, clean, noise, 0.5), 1.0, 1e-12);
  std::vector<double> doubled(noisy.size());
  for (std::size_t k = 0; k < noisy.size(); ++k) doubled[k] = clean[k] + 2.0 * noise[k];
  EXPECT_NEAR(noise_gain(doubled, clean, noise, 0.5), 2.0, 1e-12);
}

TEST(MetricsTest, ExponentialGrowthDivergesButStationaryNoiseDoesNot) {
  MetricOptions o;
  const std::size_t n = 400;
  std::vector<double> f(n, 1.0);
  std::vector<double> grow(n);
  for (std::size_t k = 0; k < n; ++k) grow[k] = 1.0 + std::pow(1.05, static_cast<double>(k));
  std::size_t at = 0;
  EXPECT_TRUE(is_divergent(grow, f, o, at));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1e4);  // huge but stationary
  std::vector<double> noisy(n);
  for (auto& v : noisy) v = 1.0 + normal(rng);
  EXPECT_FALSE(is_divergent(noisy, f, o, at));
  noisy[123] = std::nan("");
  EXPECT_TRUE(is_divergent(noisy, f, o, at));
  EXPECT_EQ(at, 123u);
}

TEST(MetricsTest, BadOptionsThrow) {
  MetricOptions o;
  o.band_abs = 0.0;
  EXPECT_ANY_THROW(o.validate());
  o = MetricOptions{};
  o.steady_fraction = 1.5;
  EXPECT_ANY_THROW(o.validate());
}

}  // namespace
}  // namespace qc
