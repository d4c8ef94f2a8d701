// SPDX-License-Identifier: MIT
#include "quadcert/certify/performance.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../support/performance_test_util.h"
#include "quadcert/certify/sampled_region.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

using namespace performance_test;  // NOLINT: the shared stand-in and plane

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

TEST(PerformanceTest, APointIsOneSimulationAndABoxIsNeverEvaluated) {
  std::atomic<long> calls{0};
  const auto c = make_performance_condition(linear_metric(&calls));
  EXPECT_EQ(c->kind(), ConditionKind::kSimulated);
  EXPECT_EQ(c->samples_per_axis(), 4);
  ASSERT_EQ(c->inputs().size(), 2u);
  EXPECT_EQ(c->inputs()[1].key, "b");
  EXPECT_EQ(c->inputs()[1].source, InputSource::kScenario);
  EXPECT_EQ(c->evaluate(std::vector<double>{1.0, 2.0}), std::vector<double>{30.0 - 12.0});
  EXPECT_EQ(calls.load(), 1);
  EXPECT_THROW(c->evaluate(std::vector<Interval>{Interval(1.0), Interval(2.0)}), std::logic_error);
  PerformanceSettings diverging = linear_metric();
  diverging.simulate = [](const std::map<std::string, double>&) {
    return std::map<std::string, double>{{"max_tilt_deg", 0.0}, {"diverged", 1.0}};
  };
  EXPECT_EQ(make_performance_condition(diverging)->evaluate(std::vector<double>{1.0, 2.0})[0],
            -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace qc
