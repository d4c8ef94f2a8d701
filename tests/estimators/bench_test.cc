// SPDX-License-Identifier: MIT
#include "estimators/bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace qc {
namespace {

EstimatorBenchOptions small_options() {
  EstimatorBenchOptions o = quick_options(EstimatorBenchOptions{});
  o.closed_loop_duration_s = 2.5;  // the §5.2 loop diverges at about 2.35 s
  return o;
}

std::string error_of(const std::string& toml) {
  try {
    parse_bench_config(toml, "test.toml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(BenchTest, DefaultConfigFileEqualsTheBuiltInDefaults) {
  const auto f = load_bench_config(std::string(QUADCERT_SOURCE_DIR) +
                                   "/reports/estimator-bench/default-config.toml");
  const EstimatorBenchOptions d;
  EXPECT_EQ(f.duration_s, d.duration_s);
  EXPECT_EQ(f.sample_periods_s, d.sample_periods_s);
  EXPECT_EQ(f.seed, d.seed);
  EXPECT_EQ(f.threads, d.threads);
  EXPECT_EQ(f.estimators, d.estimators);
  EXPECT_EQ(f.omega0_matches, d.omega0_matches);
  EXPECT_EQ(f.drive, d.drive);
  EXPECT_EQ(f.nominal.beta1, d.nominal.beta1);
  EXPECT_EQ(f.nominal.beta2, d.nominal.beta2);
  EXPECT_EQ(f.nominal.b0, d.nominal.b0);
  EXPECT_EQ(f.nominal.alpha, d.nominal.alpha);
  EXPECT_EQ(f.nominal.delta1, d.nominal.delta1);
  EXPECT_EQ(f.gain_scales, d.gain_scales);
  EXPECT_EQ(f.delta1_values, d.delta1_values);
  EXPECT_EQ(f.map_gain_range, d.map_gain_range);
  EXPECT_EQ(f.map_delta1_range, d.map_delta1_range);
  EXPECT_EQ(f.map_points, d.map_points);
  EXPECT_EQ(f.amplitude, d.amplitude);
  EXPECT_EQ(f.ramp_slope, d.ramp_slope);
  EXPECT_EQ(f.sine_frequencies_hz, d.sine_frequencies_hz);
  EXPECT_EQ(f.chirp_start_hz, d.chirp_start_hz);
  EXPECT_EQ(f.chirp_end_hz, d.chirp_end_hz);
  EXPECT_EQ(f.recorded, d.recorded);
  EXPECT_EQ(f.recorded_axis, d.recorded_axis);
  EXPECT_EQ(f.recorded_duration_s, d.recorded_duration_s);
  EXPECT_EQ(f.noise_std, d.noise_std);
  EXPECT_EQ(f.closed_loop_duration_s, d.closed_loop_duration_s);
  EXPECT_EQ(f.metrics.band_abs, d.metrics.band_abs);
  EXPECT_EQ(f.metrics.band_rel, d.metrics.band_rel);
  EXPECT_EQ(f.metrics.settle_window_s, d.metrics.settle_window_s);
  EXPECT_EQ(f.metrics.steady_fraction, d.metrics.steady_fraction);
  EXPECT_EQ(f.metrics.divergence_growth, d.metrics.divergence_growth);
  EXPECT_EQ(f.metrics.divergence_factor, d.metrics.divergence_factor);
  EXPECT_EQ(f.metrics.divergence_floor, d.metrics.divergence_floor);
}

TEST(BenchTest, ConfigErrorsNameTheKey) {
  EXPECT_NE(error_of("bogus = 1\n").find("bogus"), std::string::npos);
  EXPECT_NE(error_of("[gains]\nbeta3 = 1.0\n").find("gains.beta3"), std::string::npos);
  EXPECT_NE(error_of("sample_periods_s = [0.001, -0.002]\n").find("sample_periods_s"),
            std::string::npos);
  EXPECT_NE(error_of("[gains]\nbeta1 = 0.0\n").find("gains.beta1"), std::string::npos);
  EXPECT_NE(error_of("[gains]\nscales = []\n").find("gains.scales"), std::string::npos);
  EXPECT_NE(error_of("[signals]\nnoise_std = []\n").find("signals.noise_std"), std::string::npos);
  EXPECT_NE(error_of("estimators = [\"kalman\"]\n").find("estimators"), std::string::npos);
  EXPECT_NE(error_of("duration_s = \"long\"\n").find("duration_s"), std::string::npos);
  EXPECT_NE(error_of("[map]\npoints = [3]\n").find("map.points"), std::string::npos);
  EXPECT_NE(error_of("duration_s = [\n").find("test.toml"), std::string::npos);
  EXPECT_EQ(error_of("duration_s = 0.5\n"), "");
}

TEST(BenchTest, ResultsDoNotDependOnTheThreadCount) {
  EstimatorBenchOptions a = small_options();
  a.threads = 1;
  EstimatorBenchOptions b = a;
  b.threads = 2;
  const auto ra = run_estimator_bench(a);
  const auto rb = run_estimator_bench(b);
  ASSERT_EQ(ra.records.size(), rb.records.size());
  for (std::size_t i = 0; i < ra.records.size(); ++i) {
    const auto& x = ra.records[i].metrics;
    const auto& y = rb.records[i].metrics;
    auto same = [](double p, double q) { return (std::isnan(p) && std::isnan(q)) || p == q; };
    EXPECT_TRUE(same(x.convergence_time_abs_s, y.convergence_time_abs_s)) << i;
    EXPECT_TRUE(same(x.steady_rms_error, y.steady_rms_error)) << i;
    EXPECT_TRUE(same(x.noise_gain, y.noise_gain)) << i;
    EXPECT_EQ(x.diverged, y.diverged) << i;
  }
}

TEST(BenchTest, PredictedStabilityAgreesWithSimulationAndReplayIsBitIdentical) {
  const auto r = run_estimator_bench(small_options());
  ASSERT_EQ(r.stability.size(), 3u * 2u * r.variants.size());
  for (const auto& row : r.stability) {
    EXPECT_TRUE(row.agrees) << row.axis << " T = " << row.sample_period_s << " "
                            << r.variants[row.variant].label;
  }
  EXPECT_TRUE(r.replay.bit_identical);
  EXPECT_GT(r.replay.samples, 0);
  // Paper's ESO at T = 2 ms: forward-Euler map unstable for Table 2 (DiscreteStabilityTest),
  // so the verdict must be false.
  EXPECT_FALSE(r.paper_eso_stable_at_all_periods);
  EXPECT_EQ(r.paper_eso_stability.verdict, Verdict::kViolated);
  EXPECT_GT(r.paper_eso_stability.value, 1.0);  // the T = 2 ms map
  EXPECT_EQ(r.paper_eso_stability.threshold, 1.0);
  ASSERT_TRUE(r.paper_eso_stability.counterexample.has_value());
  // Every record of a linear ESO, which is stable at both T with Table 2's β1 (ρ = 0.3, 0.4),
  // at κ = 1 and no noise converges on the step.
  for (const auto& b : r.records) {
    if (!is_nonlinear(r.variants[b.variant].kind) && b.signal == 0 && b.gain_scale == 1.0 &&
        b.noise_std == 0.0) {
      EXPECT_TRUE(std::isfinite(b.metrics.convergence_time_abs_s)) << r.variants[b.variant].label;
    }
  }
}

TEST(BenchTest, MatchedOmega0FollowsItsDefinition) {
  EsoGains g;  // β1 = 1400, β2 = 2.9e4, δ1 = 0.01, α = 0.5
  EXPECT_DOUBLE_EQ(matched_omega0(g, Omega0Match::kBeta1), 700.0);
  EXPECT_NEAR(matched_omega0(g, Omega0Match::kBeta2Linear), std::sqrt(2.9e5), 1e-9);
  EXPECT_THROW(parse_omega0_match("beta3"), InvalidInput);
}

}  // namespace
}  // namespace qc
