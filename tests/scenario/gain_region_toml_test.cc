// SPDX-License-Identifier: MIT
#include "quadcert/scenario/gain_region_toml.h"

#include <gtest/gtest.h>

#include <string>

#include "quadcert/certify/conditions.h"
#include "quadcert/scenario/scenario_toml.h"

namespace qc {
namespace {

const char* const kGood = R"(conditions = ["eso-condition"]
attitude_axes = ["roll"]
max_depth = 12
resolution = 32
[parameters]
"attitude.roll.beta1" = [1.0, 4000.0]
"attitude.roll.beta2" = [0.0, 4.0e5]
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_gain_region_config(text, "cfg.toml", sets);
  } catch (const GainRegionConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GainRegionTomlTest, ReadsAConfigWithTheScenarioValuesAsFixedValuesAndPaperPoint) {
  const GainRegionOptions o = parse_gain_region_config(kGood, "cfg.toml");
  ASSERT_EQ(o.parameters.size(), 2u);
  EXPECT_EQ(o.parameters[0].key, "attitude.roll.beta1");
  EXPECT_EQ(o.parameters[1].hi, 4.0e5);
  EXPECT_EQ(o.max_depth, 12);
  EXPECT_EQ(o.resolution, 32);
  EXPECT_EQ(o.values.at("attitude.roll.beta1"), 1.4e3);  // Table 2, the paper's point
  EXPECT_EQ(o.values.at("scenario.sample_period_s"), 1e-3);
}

TEST(GainRegionTomlTest, SetOverridesTopLevelKeysAndTableEntries) {
  const GainRegionOptions o =
      parse_gain_region_config(kGood, "cfg.toml",
                               {"max_depth=3", "parameters.attitude.roll.beta1=[10, 20]",
                                "values.scenario.sample_period_s=0.002"});
  EXPECT_EQ(o.max_depth, 3);
  EXPECT_EQ(o.parameters[0].lo, 10.0);
  EXPECT_EQ(o.parameters[0].hi, 20.0);
  EXPECT_EQ(o.values.at("scenario.sample_period_s"), 0.002);
}

TEST(GainRegionTomlTest, BadInputIsRejectedWithTheLocationAndTheKey) {
  std::string e = error_of(std::string(kGood) + "bogus = 1\n");
  EXPECT_NE(e.find("cfg.toml:8:"), std::string::npos) << e;  // bogus sits after [parameters]
  e = error_of(std::string("colour = 1\n") + kGood);
  EXPECT_NE(e.find("cfg.toml:1:10: colour: unknown key"), std::string::npos) << e;
  e = error_of(kGood, {"parameters.attitude.roll.beta1=[5, 1]"});
  EXPECT_NE(e.find("empty or inverted"), std::string::npos) << e;
  e = error_of(kGood, {"parameters.attitude.roll.beta1=[5, 5]"});
  EXPECT_NE(e.find("empty or inverted"), std::string::npos) << e;
  e = error_of(kGood, {"parameters.attitude.roll.gamma9=[0, 1]"});
  EXPECT_NE(e.find("unknown parameter \"attitude.roll.gamma9\""), std::string::npos) << e;
  e = error_of(
      std::string(kGood).replace(std::string(kGood).find("max_depth = 12"), 14, "max_depth = 0"));
  EXPECT_NE(e.find("max_depth"), std::string::npos) << e;
  e = error_of(kGood, {"resolution=0"});
  EXPECT_NE(e.find("resolution"), std::string::npos) << e;
  e = error_of(kGood, {"parameters.scenario.sample_period_s=[0.001, 0.002]"});
  EXPECT_NE(e.find("does not apply to parameter scenario.sample_period_s"), std::string::npos) << e;
  e = error_of(kGood, {"conditions=[\"warp-drive\"]"});
  EXPECT_NE(e.find("unknown"), std::string::npos) << e;
  // A --set value that is not TOML is read as a string and keeps its source for the message.
  e = error_of(std::string(kGood) + "[performance]\nmetric = \"max_tilt_deg\"\nbound = 1\n",
               {"conditions=[\"performance\"]", "performance.bound=abc"});
  EXPECT_NE(e.find("--set performance.bound=abc"), std::string::npos) << e;
  EXPECT_EQ(e.find(":0:0"), std::string::npos) << e;
  e = error_of("conditions = [\"eso-condition\"\n");
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

/// A condition that reads a scenario key under a name the scenario does not define (as if
/// scenario/ had renamed attitude.roll.beta1).
class RenamedKeyCondition final : public TemplatedCondition<RenamedKeyCondition> {
 public:
  std::string name() const override { return "renamed-key"; }
  std::string claim() const override { return "a test condition"; }
  std::vector<ConditionInput> inputs() const override {
    return {{"attitude.roll.beta_one", "1/s", InputSource::kScenario}};
  }
  std::vector<MarginSpec> margin_specs() const override { return {{"m", "", true}}; }
  template <class S>
  std::vector<S> margins(const std::vector<S>& v) const {
    return {v[0]};
  }
};

TEST(GainRegionTomlTest, RangesAndFixedValuesFollowTheScenarioRulesOfSimulate) {
  // simulate rejects beta1 <= 0: so does a range reaching it, naming key, range and rule.
  std::string e = error_of(kGood, {"parameters.attitude.roll.beta1=[-100, 1000]"});
  EXPECT_NE(e.find("parameters.attitude.roll.beta1: range [-100, 1000]"), std::string::npos) << e;
  EXPECT_NE(e.find("attitude.roll.beta1 = -100: must be finite and > 0"), std::string::npos) << e;
  // Both ends are checked: eso_alpha must be in (0, 1].
  e = error_of(R"(conditions = ["eso-linear-discrete"]
attitude_axes = ["roll"]
[parameters]
"attitude.roll.eso_alpha" = [0.5, 1.5]
)");
  EXPECT_NE(e.find("cfg.toml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("attitude.roll.eso_alpha = 1.5: must be in (0, 1]"), std::string::npos) << e;
  // A fixed value is held to the same rules, at its own entry.
  e = error_of(kGood, {"values.scenario.sample_period_s=-1"});
  EXPECT_NE(e.find("values.scenario.sample_period_s: scenario.sample_period_s = -1"),
            std::string::npos)
      << e;
  // An end at the limit of an open rule (beta2 > 0 at 0, the presets' ranges) is accepted:
  // every other point of the range is allowed.
  EXPECT_EQ(error_of(kGood), "");
  EXPECT_EQ(error_of(kGood, {"parameters.attitude.roll.beta1=[0, 1000]"}), "");
}

TEST(GainRegionTomlTest, AConditionsScenarioKeysAreResolvedAgainstTheScenarioAtStartUp) {
  const auto numbers = scenario_numbers(load_scenario("paper-sim"));
  // Every condition's declared keys exist (scenario keys in the scenario, own keys with a
  // default).
  for (const auto& name : condition_names()) {
    EXPECT_NO_THROW(check_condition_keys(*make_condition(name, {}), numbers)) << name;
  }
  // A renamed key fails before any work, with a message naming it.
  try {
    check_condition_keys(RenamedKeyCondition{}, numbers);
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("renamed-key"), std::string::npos) << m;
    EXPECT_NE(m.find("\"attitude.roll.beta_one\""), std::string::npos) << m;
  }
  // The same for a real condition whose key the scenario lost: the config reader says so.
  auto without = numbers;
  without.erase("attitude.roll.beta2");
  try {
    check_condition_keys(*make_condition("eso-condition", {}), without);
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("attitude.roll.beta2"), std::string::npos) << e.what();
  }
}

TEST(GainRegionTomlTest, EveryPresetReadsAndValidates) {
  EXPECT_GE(gain_region_preset_names().size(), 3u);
  for (const auto& name : gain_region_preset_names()) {
    const GainRegionOptions o = gain_region_preset(name);
    EXPECT_FALSE(o.parameters.empty()) << name;
    EXPECT_NO_THROW(o.validate()) << name;
  }
  EXPECT_THROW(gain_region_preset("no-such-preset"), GainRegionConfigError);
}

// Inputs on which fuzz/ found bugs of toml++ 3.3.0 (Debian 12's), seen only with the parser
// compiled in and sanitized (QC_FUZZ_TOML_HEADER_ONLY=ON): a bare "γ" (U+03B3) reaches
// TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace (toml++ issue #295), and "[" followed
// by a newline fails parse_key's assertion. Debian's library rejects both as malformed TOML,
// which is what the reader must keep doing.
TEST(GainRegionTomlTest, FuzzRegressionsInputsThatHitToml330BugsAreMalformedToml) {
  for (const char* name :
       {"scenario/toml-unreachable-u03b3.toml", "gain_region_config/toml-parse-key-assert.toml"}) {
    const std::string path =
        std::string(QUADCERT_SOURCE_DIR) + "/tests/data/fuzz-regressions/" + name;
    try {
      load_gain_region_config(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const GainRegionConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("malformed TOML"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace qc
