// SPDX-License-Identifier: MIT
#include "quadcert/certify/sampled_region.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "../support/performance_test_util.h"
#include "quadcert/certify/conditions.h"
#include "quadcert/certify/performance.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

using namespace performance_test;  // NOLINT: the shared stand-in and plane

TEST(SampledRegionTest, EachGridCentreIsJudgedOnceAndNeverCertified) {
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

TEST(SampledRegionTest, ResultsDoNotDependOnTheThreadCount) {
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

TEST(SampledRegionTest, ARigorousConditionIsNotSampled) {
  const auto c = make_condition("eso-condition", {});
  RegionOptions o;
  o.parameters = {{"attitude.roll.beta1", "", 1.0, 2.0}, {"attitude.roll.beta2", "", 1.0, 2.0}};
  EXPECT_THROW(sample_region(*c, o), std::logic_error);
}

TEST(SampledRegionTest, TheResultSaysItWasSampled) {
  const RegionResult r = sample_performance(linear_metric(), plane());
  EXPECT_EQ(r.kind, ConditionKind::kSimulated);
  EXPECT_EQ(r.condition, "performance");
  EXPECT_FALSE(r.tightest_certified.has_value());
}

}  // namespace
}  // namespace qc
