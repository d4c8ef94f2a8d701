// SPDX-License-Identifier: MIT
#include "quadcert/certify/performance.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

#include "../../examples/consumer/linear_adrc.h"
#include "../support/performance_test_util.h"
#include "quadcert/certify/gain_region.h"
#include "quadcert/certify/sampled_region.h"
#include "quadcert/core/error.h"
#include "quadcert/sim/closed_loop.h"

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

// A user's attitude controller (control/user_attitude.h: the linear ADRC of
// examples/consumer/linear_adrc.h) under the performance condition, its gains in the box.
// GIVEN a box of the linear ADRC's controller bandwidth ω_c in [10, 40] rad/s, two samples
// (centres 17.5 and 32.5) WHEN gain-region's performance condition judges max_tilt_deg
// THEN the factory receives exactly the centres, and the cells' verdicts are those of the
// same runs made directly: holds-on-samples where the run's tilt is <= the bound.
TEST(PerformanceTest, UserControllerPerformanceDecidesABoxOfTheUserControllersGains) {
  ClosedLoopSetup base = paper_sim_setup();
  base.duration_s = 5.0;
  std::mutex mutex;
  std::set<double> seen;
  const UserControllerAtGains at = [&](const std::map<std::string, double>& gains, double T) {
    auto g = example::default_linear_adrc_gains();
    const double wc = gains.at("ladrc.controller_bandwidth_rad_s");
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen.insert(wc);
    }
    for (auto& a : g) a.controller_bandwidth_rad_s = wc;
    return std::make_unique<example::LinearAdrc>(g, T);
  };
  // The reference values: the same runs, made here.
  std::vector<double> tilt;
  for (double wc : {17.5, 32.5}) {
    ClosedLoopSetup s = base;
    auto g = example::default_linear_adrc_gains();
    for (auto& a : g) a.controller_bandwidth_rad_s = wc;
    set_user_controller(s, example::linear_adrc_factory(g));
    const SimulationResult r = simulate(s);
    ASSERT_FALSE(r.diverged);
    tilt.push_back(r.metrics.max_tilt_deg);
  }
  ASSERT_NE(tilt[0], tilt[1]);
  const double bound = 0.5 * (tilt[0] + tilt[1]);  // one cell holds, the other does not
  GainRegionOptions o;
  o.conditions = {"performance"};
  o.parameters = {{"ladrc.controller_bandwidth_rad_s", "rad/s", 10.0, 40.0}};
  o.settings.performance = user_controller_performance(
      base, "linear-adrc", at, {"ladrc.controller_bandwidth_rad_s"}, "max_tilt_deg", bound);
  o.settings.performance.samples_per_axis = 2;
  o.threads = 2;
  const GainRegionResult r = run_gain_region(o);
  EXPECT_EQ(seen, (std::set<double>{17.5, 32.5}));
  ASSERT_EQ(r.regions.size(), 1u);
  ASSERT_EQ(r.regions[0].leaves.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Verdict expected =
        tilt[std::size_t(i)] <= bound ? Verdict::kHoldsOnSamples : Verdict::kFalsified;
    EXPECT_EQ(r.regions[0].leaves[std::size_t(i)].decision.verdict, expected) << "cell " << i;
  }
  EXPECT_THROW(user_controller_performance(base, "x", at, {}, "max_tilt_deg", 1.0), InvalidInput);
  EXPECT_THROW(user_controller_performance(base, "x", nullptr, {"k"}, "max_tilt_deg", 1.0),
               InvalidInput);
}

}  // namespace
}  // namespace qc
