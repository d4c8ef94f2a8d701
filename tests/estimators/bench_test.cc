// SPDX-License-Identifier: MIT
#include "quadcert/estimators/bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadcert/core/error.h"

namespace qc {
namespace {

EstimatorBenchOptions small_options() {
  EstimatorBenchOptions o = quick_options(EstimatorBenchOptions{});
  o.closed_loop_duration_s = 2.5;  // the §5.2 loop diverges at about 2.35 s
  return o;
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

namespace qc {
namespace {

TEST(BenchTest, TheDefaultConfigurationsSizeIsCountedCaseByCase) {
  // 6 variants (2 nonlinear, 2 linear x 2 matchings) x 2 periods x (7 signals x 6 scales x
  // 5 delta1 x 3 noise levels + 17 x 13 map points + 3 stability rows), each 4 s (the longest
  // signal, the recording) at T = 1 ms.
  const EstimatorBenchOptions o;
  EXPECT_DOUBLE_EQ(o.total_estimator_steps(),
                   6.0 * 2.0 * (7.0 * 6.0 * 5.0 * 3.0 + 17.0 * 13.0 + 3.0) * 4.0 / 0.001);
  EXPECT_LE(o.total_estimator_steps(), kMaxBenchEstimatorSteps);
}

}  // namespace
}  // namespace qc
