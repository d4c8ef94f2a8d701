// SPDX-License-Identifier: MIT
#include "quadcert/certify/condition_inputs.h"

#include <gtest/gtest.h>

#include "quadcert/core/interval.h"

namespace qc {
namespace {

TEST(ConditionInputsTest, SlotsFollowTheOrderOfDeclarationAndKeepTheSource) {
  InputList list;
  const InputSlot t = list.scenario_key(kSamplePeriodKey, "s");
  const InputSlot own = list.condition_key("my_condition.limit", "deg");
  ASSERT_EQ(list.inputs().size(), 2u);
  EXPECT_EQ(t.index, 0u);
  EXPECT_EQ(own.index, 1u);
  EXPECT_EQ(list.inputs()[0].source, InputSource::kScenario);
  EXPECT_EQ(list.inputs()[1].source, InputSource::kCondition);
  EXPECT_EQ(list.inputs()[1].unit, "deg");
  const std::vector<double> v = {0.001, 60.0};
  const InputValues<double> in(v);
  EXPECT_EQ(in[own], 60.0);
}

TEST(ConditionInputsTest, EsoGainsAreDeclaredAndReadInOnePlace) {
  InputList list;
  const EsoGainSlots betas = EsoGainSlots::declare(list, "pitch", EsoGainInputs::kBetas);
  const EsoGainSlots all = EsoGainSlots::declare(list, "yaw", EsoGainInputs::kAll);
  ASSERT_EQ(list.inputs().size(), 6u);
  EXPECT_EQ(list.inputs()[0].key, "attitude.pitch.beta1");
  EXPECT_EQ(list.inputs()[4].key, "attitude.yaw.eso_alpha");
  EXPECT_EQ(list.inputs()[5].key, "attitude.yaw.delta1");
  EXPECT_FALSE(betas.alpha.has_value());
  const std::vector<Interval> v = {Interval(1.0), Interval(2.0),  Interval(3.0),
                                   Interval(4.0), Interval(0.25), Interval(0.5)};
  const InputValues<Interval> in(v);
  const EsoGainsOf<Interval> g = all.read(in);
  EXPECT_EQ(g.beta1.lo(), 3.0);
  EXPECT_EQ(g.alpha.lo(), 0.25);
  EXPECT_EQ(g.delta1.lo(), 0.5);
  const EsoGainsOf<Interval> b = betas.read(in);
  EXPECT_EQ(b.beta2.lo(), 2.0);
  EXPECT_EQ(b.delta1.lo(), EsoGains{}.delta1);  // not declared: the default
}

TEST(ConditionInputsTest, PositionGainsAreDeclaredAndReadInOnePlace) {
  InputList list;
  const PositionAxisSlots z =
      PositionAxisSlots::declare(list, "z", PositionGainInputs::kSaturation);
  const PositionAxisSlots x = PositionAxisSlots::declare(list, "x", PositionGainInputs::kAll);
  ASSERT_EQ(list.inputs().size(), 6u);
  EXPECT_EQ(list.inputs()[1].key, "position.z.n");
  EXPECT_EQ(list.inputs()[4].key, "position.x.k");
  EXPECT_EQ(list.inputs()[5].unit, "s/m");
  EXPECT_EQ(z.all().size(), 2u);
  EXPECT_EQ(x.all().size(), 4u);
  const std::vector<double> v = {1.0, 2.0, 5.0, 0.5, 2.3, 7.5};
  const PositionAxisGains g = x.read(InputValues<double>(v));
  EXPECT_EQ(g, (PositionAxisGains{5.0, 0.5, 2.3, 7.5}));
  EXPECT_EQ(z.read(InputValues<double>(v)).n, 2.0);
}

TEST(ConditionInputsTest, DeclaredScenarioKeyUnitIsTheUnitTheGainsAreDeclaredWith) {
  EXPECT_EQ(declared_scenario_key_unit("position.x.k"), "1/m");
  EXPECT_EQ(declared_scenario_key_unit("position.z.l"), "s/m");
  EXPECT_EQ(declared_scenario_key_unit("position.y.m"), "m/s^2");
  EXPECT_EQ(declared_scenario_key_unit("attitude.yaw.beta1"), "1/s");
  EXPECT_EQ(declared_scenario_key_unit("attitude.roll.delta1"), "rad/s");
  EXPECT_EQ(declared_scenario_key_unit(kSamplePeriodKey), "s");
  EXPECT_EQ(declared_scenario_key_unit("vehicle.mass_kg"), "");  // no condition declares it
}

}  // namespace
}  // namespace qc
