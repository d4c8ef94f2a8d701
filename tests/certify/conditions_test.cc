// SPDX-License-Identifier: MIT
#include "quadcert/certify/conditions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(ConditionsTest, UnknownNamesAndAxesAreRejected) {
  EXPECT_THROW(make_condition("no-such-condition", {}), InvalidInput);
  ConditionSettings s;
  s.attitude_axes = {"heave"};
  EXPECT_THROW(make_condition("eso-condition", s), InvalidInput);
}

TEST(ConditionsTest, EveryNamedConditionIsBuiltAndDeclaresWhereEachKeyComesFrom) {
  // Own keys are those with defaults; every other input is a scenario key (checked against
  // the scenario by scenario/gain_region_toml.h at start-up).
  for (const auto& name : condition_names()) {
    const auto c = make_condition(name, {});
    EXPECT_EQ(c->name(), name);
    const auto defaults = condition_defaults(name);
    for (const auto& in : c->inputs()) {
      EXPECT_EQ(in.source == InputSource::kCondition, defaults.count(in.key) == 1)
          << name << ": " << in.key;
    }
  }
}

TEST(ConditionsTest, OnlyPerformanceIsJudgedBySimulation) {
  for (const auto& name : condition_names()) {
    const auto c = make_condition(name, {});
    const bool simulated = name == "performance";
    EXPECT_EQ(c->kind(), simulated ? ConditionKind::kSimulated : ConditionKind::kRigorous);
    EXPECT_EQ(c->holds_verdict(), simulated ? Verdict::kHoldsOnSamples : Verdict::kCertified);
  }
}

TEST(ConditionsTest, SingleAxisConditionsRefuseSeveralAxes) {
  ConditionSettings s;
  s.attitude_axes = {"roll", "pitch"};
  EXPECT_THROW(make_condition("theorem2-23", s), InvalidInput);
  EXPECT_THROW(make_condition("eso-discrete-roa", s), InvalidInput);
  EXPECT_NO_THROW(make_condition("eso-linear-discrete", s));
}

}  // namespace
}  // namespace qc
