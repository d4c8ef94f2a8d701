// SPDX-License-Identifier: MIT
#include "quadcert/scenario/estimator_bench_toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadcert/core/error.h"

namespace qc {
namespace {

std::string error_of(const std::string& toml) {
  try {
    parse_bench_config(toml, "test.toml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorBenchTomlTest, DefaultConfigFileEqualsTheBuiltInDefaults) {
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

TEST(EstimatorBenchTomlTest, ConfigErrorsNameTheKey) {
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

TEST(EstimatorBenchTomlTest, ConfigErrorsGiveTheFileLineAndColumn) {
  EXPECT_EQ(error_of("duration_s = 1.0\nbogus = 1\n").rfind("test.toml:2:1: ", 0), 0u)
      << error_of("duration_s = 1.0\nbogus = 1\n");
  // A range error is reported where the value was set (line 2, column 9 of "beta1 = 0.0").
  EXPECT_EQ(error_of("[gains]\nbeta1 = 0.0\n").rfind("test.toml:2:9: gains.beta1 = 0", 0), 0u)
      << error_of("[gains]\nbeta1 = 0.0\n");
  EXPECT_EQ(error_of("[map]\npoints = [201, 3]\n").rfind("test.toml:2:10: map.points = 201", 0), 0u)
      << error_of("[map]\npoints = [201, 3]\n");
}

// The falsify reader's fuzz finding, here found by reading the code (the estimator-bench harness
// reproduces it on these inputs): the integer keys asked toml++'s value<int64_t>() for a float
// before refusing it, undefined behaviour beyond 2^63. They are refused as any float is.
TEST(EstimatorBenchTomlTest, FuzzRegressionsAFloatBeyondInt64ForAnIntegerKeyIsRefused) {
  const std::string dir = std::string(QUADCERT_SOURCE_DIR) + "/tests/data/fuzz-regressions/";
  const auto message = [](const std::string& path) {
    try {
      load_bench_config(path);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir + "estimator_bench_config/threads-1e200.toml")
                .find("threads: expected an integer, got a floating-point number"),
            std::string::npos);
  EXPECT_NE(message(dir + "estimator_bench_config/seed-minus-1e300.toml")
                .find("seed: expected an integer >= 0, got a floating-point number"),
            std::string::npos);
  EXPECT_NE(error_of("threads = 2.0\n").find("expected an integer"), std::string::npos);
}

}  // namespace
}  // namespace qc
