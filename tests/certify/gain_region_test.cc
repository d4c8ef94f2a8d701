// SPDX-License-Identifier: MIT
#include "quadcert/certify/gain_region.h"

#include <gtest/gtest.h>

#include "quadcert/core/error.h"

namespace qc {
namespace {

/// A run of eso-condition and performance over (β1, β2) of roll, with a stand-in simulation
/// whose metric is β1/1000: the bound 2 holds on the cells whose centre has β1 <= 2000.
GainRegionOptions mixed_run() {
  GainRegionOptions o;
  o.source = "test";
  o.conditions = {"eso-condition", "performance"};
  o.parameters = {{"attitude.roll.beta1", "", 100.0, 3000.0},
                  {"attitude.roll.beta2", "", 0.0, 1.0e7}};
  o.values = {{"attitude.roll.beta1", 1.4e3}, {"attitude.roll.beta2", 2.9e4}};
  o.max_depth = 8;
  o.resolution = 16;
  PerformanceSettings& p = o.settings.performance;
  p.metric = "m";
  p.bound = 2.0;
  p.samples_per_axis = 2;
  p.keys = {"attitude.roll.beta1", "attitude.roll.beta2"};
  p.simulate = [](const std::map<std::string, double>& v) {
    return std::map<std::string, double>{{"m", v.at("attitude.roll.beta1") / 1000.0}};
  };
  return o;
}

TEST(GainRegionTest, APerformanceConditionIsSampledAndNeverRechecked) {
  GainRegionOptions o = mixed_run();
  o.recheck = true;
  const GainRegionResult r = run_gain_region(o);
  ASSERT_EQ(r.regions.size(), 2u);
  EXPECT_EQ(r.regions[0].kind, ConditionKind::kRigorous);
  EXPECT_GT(r.regions[0].certified_fraction, 0.0);
  const RegionResult& perf = r.regions[1];
  EXPECT_EQ(perf.kind, ConditionKind::kSimulated);
  EXPECT_EQ(perf.leaves.size(), 4u);
  EXPECT_EQ(perf.summary.at("violations"), 2.0);  // the centres at β1 = 2275
  EXPECT_EQ(perf.certified_fraction, 0.0);
  ASSERT_TRUE(perf.reference.has_value());
  EXPECT_EQ(perf.reference->verdict, Verdict::kHoldsOnSamples);  // β1 = 1400
  ASSERT_EQ(r.rechecks.size(), 2u);
  EXPECT_GT(r.rechecks[0].certified_boxes, 0);
  EXPECT_EQ(r.rechecks[1].certified_boxes, 0);
  EXPECT_NE(r.claims[1].find("judged by simulation"), std::string::npos);
}

TEST(GainRegionTest, ASimulatedConditionLeavesAnEmptyFinishedStateForTheCheckpoint) {
  GainRegionOptions o = mixed_run();
  o.conditions = {"performance", "eso-condition"};
  std::size_t states_seen = 0;
  GainRegionRunControl control;
  control.after_chunk = [&](std::size_t condition, const std::vector<const RegionState*>& states,
                            bool) {
    EXPECT_EQ(condition, 1u);  // only the branch and bound has chunks
    ASSERT_EQ(states.size(), 2u);
    EXPECT_TRUE(states[0]->finished());
    EXPECT_TRUE(states[0]->leaves.empty());
    ++states_seen;
  };
  (void)run_gain_region(o, control);
  EXPECT_GT(states_seen, 0u);
}

TEST(GainRegionTest, PerformanceSettingsAreCheckedBeforeAnyRun) {
  GainRegionOptions o = mixed_run();
  o.settings.performance.max_simulations = 3;  // 2² = 4 > 3
  EXPECT_THROW(o.validate(), InvalidInput);
  o = mixed_run();
  o.settings.performance.keys = {"attitude.roll.beta1"};  // does not read beta2
  EXPECT_THROW(o.validate(), InvalidInput);
}

}  // namespace
}  // namespace qc
