// SPDX-License-Identifier: MIT
#include "certify/performance.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "core/error.h"

namespace qc {
namespace {

/// A stand-in for simulate: metric "max_tilt_deg" = 10·a + b at the box keys (a, b), so the
/// bound 30 holds exactly where 10a + b <= 30 (a line through the grid).
PerformanceSettings linear_metric(std::atomic<long>* calls = nullptr) {
  PerformanceSettings s;
  s.metric = "max_tilt_deg";
  s.bound = 30.0;
  s.samples_per_axis = 4;
  s.simulate = [calls](const std::map<std::string, double>& v) {
    if (calls != nullptr) ++*calls;
    return std::map<std::string, double>{{"max_tilt_deg", 10.0 * v.at("a") + v.at("b")},
                                         {"diverged", 0.0}};
  };
  return s;
}

RegionOptions plane() {
  RegionOptions o;
  o.parameters = {{"a", "-", 0.0, 4.0}, {"b", "-", 0.0, 8.0}};
  o.reference_point = {1.0, 1.0};
  return o;
}

TEST(PerformanceTest, EachGridCentreIsJudgedOnceAndNeverCertified) {
  std::atomic<long> calls{0};
  const RegionResult r = sample_performance(linear_metric(&calls), plane());
  ASSERT_EQ(r.leaves.size(), 16u);
  EXPECT_EQ(calls.load(), 16 + 1);  // the grid and the reference point
  long violations = 0;
  for (const auto& leaf : r.leaves) {
    const double a = leaf.box[0].mid(), b = leaf.box[1].mid();
    EXPECT_NE(leaf.decision.verdict, Verdict::kCertified);
    const bool holds = 10.0 * a + b <= 30.0;
    EXPECT_EQ(leaf.decision.verdict, holds ? Verdict::kHoldsOnSamples : Verdict::kFalsified);
    if (!holds) {
      ++violations;
      ASSERT_TRUE(leaf.witness.has_value());
      EXPECT_DOUBLE_EQ((*leaf.witness)[0], a);
    }
  }
  // Centres a in {0.5, 1.5, 2.5, 3.5}, b in {1, 3, 5, 7}: every a = 3.5 violates (>= 36), and
  // of a = 2.5 (25 + b) only b = 7.
  EXPECT_EQ(violations, 4 + 1);
  EXPECT_EQ(r.summary.at("violations"), double(violations));
  EXPECT_EQ(r.summary.at("samples"), 16.0);
  EXPECT_EQ(r.certified_fraction, 0.0);
  EXPECT_NEAR(r.falsified_fraction, 5.0 / 16.0, 1e-15);
  ASSERT_TRUE(r.reference.has_value());
  EXPECT_EQ(r.reference->verdict, Verdict::kHoldsOnSamples);  // 10 + 1 <= 30
}

TEST(PerformanceTest, AtLeastFlipsTheComparisonAndADivergedRunViolates) {
  PerformanceSettings s = linear_metric();
  s.at_most = false;
  const RegionResult r = sample_performance(s, plane());
  // metric >= 30 holds at the 4 cells of a = 3.5 and at (2.5, 5), (2.5, 7) (30 and 32).
  EXPECT_EQ(r.summary.at("violations"), 16.0 - 6.0);
  s.simulate = [](const std::map<std::string, double>&) {
    return std::map<std::string, double>{{"max_tilt_deg", 0.0}, {"diverged", 1.0}};
  };
  EXPECT_EQ(sample_performance(s, plane()).summary.at("violations"), 16.0);
}

TEST(PerformanceTest, TooManySimulationsAndMissingSettingsAreRefusedBeforeAnyRun) {
  std::atomic<long> calls{0};
  PerformanceSettings s = linear_metric(&calls);
  s.max_simulations = 15;  // 4² = 16 > 15
  try {
    (void)sample_performance(s, plane());
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("performance.max_simulations"), std::string::npos);
  }
  EXPECT_EQ(calls.load(), 0);
  s = linear_metric();
  s.bound = std::nan("");
  EXPECT_THROW(s.validate(2), InvalidInput);
  s = linear_metric();
  s.metric.clear();
  EXPECT_THROW(s.validate(2), InvalidInput);
}

TEST(PerformanceTest, ResultsDoNotDependOnTheThreadCount) {
  RegionOptions one = plane(), two = plane();
  one.threads = 1;
  two.threads = 2;
  const RegionResult a = sample_performance(linear_metric(), one);
  const RegionResult b = sample_performance(linear_metric(), two);
  ASSERT_EQ(a.leaves.size(), b.leaves.size());
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    EXPECT_EQ(a.leaves[i].decision.verdict, b.leaves[i].decision.verdict);
    EXPECT_EQ(a.leaves[i].box[0].lo(), b.leaves[i].box[0].lo());
  }
}

}  // namespace
}  // namespace qc
