// SPDX-License-Identifier: MIT
// End-to-end tests of `quadcert gain-region`: run the built program (QUADCERT_BINARY) in a fresh
// folder and read what it wrote.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli_run.h"
#include "scenario/gain_region_toml.h"

namespace {

namespace fs = std::filesystem;

using GainRegionCliTest = qc::test::CliTest;

TEST_F(GainRegionCliTest, RecheckWithMpfiAgreesOnEveryPreset) {
  for (const auto& preset : qc::gain_region_preset_names()) {
    // v1-decrease decides each box by a search over states: a small box around Table 1.
    const std::string narrow = preset != "v1-ultimate-bound"
                                   ? ""
                                   : " --set 'parameters.position.x.k=[2.2,2.4]' --set "
                                     "'parameters.position.x.l=[7,8]' --set "
                                     "'parameters.v1_decrease.r=[0.5,2]' --set max_depth=4";
    const int code =
        run("gain-region --preset " + preset +
            " --set max_depth=12 --set resolution=32 --no-maps --recheck --out r" + narrow);
    EXPECT_TRUE(code == 0 || code == 1) << preset << ": " << read("stderr.txt");
    const std::string out = read("stdout.txt");
    EXPECT_NE(out.find("certified boxes agree"), std::string::npos) << preset << out;
    const auto j = nlohmann::json::parse(read("r/region.json"));
    for (const auto& c : j["conditions"]) {
      EXPECT_EQ(c["recheck"]["disagreements"], 0) << preset;
      EXPECT_EQ(c["recheck"]["agreed"], c["recheck"]["certified_boxes"]) << preset;
    }
  }
}

TEST_F(GainRegionCliTest,
       ThePapersRollEsoAtOneMillisecondIsLinearStableButViolatesTheQuotedCondition) {
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --out r"), 1);
  const auto j = nlohmann::json::parse(read("r/region.json"));
  EXPECT_EQ(j["conditions"][0]["name"], "eso-linear-discrete");
  EXPECT_EQ(j["conditions"][0]["reference"]["verdict"], "certified");
  EXPECT_EQ(j["conditions"][1]["reference"]["verdict"], "falsified");
}

TEST_F(GainRegionCliTest, V1DecreaseBadRangesNameTheKeyTheValueAndTheAllowedRange) {
  EXPECT_EQ(run("gain-region --preset v1-ultimate-bound --set 'parameters.v1_decrease.r=[0,30]' "
                "--out r"),
            2);
  const std::string err = read("stderr.txt");
  EXPECT_NE(err.find("v1_decrease.r = [0, 30]"), std::string::npos) << err;
  EXPECT_NE(err.find("[0, v1_decrease.r_outer) = [0, 20)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  EXPECT_EQ(run("gain-region --preset v1-ultimate-bound --set values.v1_decrease.d_bound_m_s2=-1 "
                "--out r"),
            2);
  EXPECT_NE(read("stderr.txt").find("v1_decrease.d_bound_m_s2 = -1: must be >= 0"),
            std::string::npos)
      << read("stderr.txt");
}

TEST_F(GainRegionCliTest, BadInputExitsWithTwoAndWritesNothing) {
  const char* const bad[] = {
      "gain-region --preset no-such-preset --out r",
      "gain-region --preset eso-gains --set 'parameters.attitude.roll.beta1=[9,1]' --out r",
      "gain-region --preset eso-gains --set 'parameters.attitude.roll.nope=[0,1]' --out r",
      "gain-region --preset eso-gains --set max_depth=0 --out r",
      "gain-region --preset eso-gains --set resolution=0 --out r",
      "gain-region --preset eso-gains --set 'parameters.position.x.k=[1,2]' --out r",
      "gain-region --out r",
      "gain-region --preset eso-gains --config x.toml --out r",
      // v1-decrease: r >= R, a negative D, a range of D, an inverted range of r, a gain <= 0,
      // and the condition on parameters it does not read (no position gains).
      "gain-region --preset v1-ultimate-bound --set 'parameters.v1_decrease.r=[0,30]' --out r",
      "gain-region --preset v1-ultimate-bound --set values.v1_decrease.d_bound_m_s2=-1 --out r",
      "gain-region --preset v1-ultimate-bound --set 'parameters.v1_decrease.d_bound_m_s2=[0,1]' "
      "--out r",
      "gain-region --preset v1-ultimate-bound --set 'parameters.v1_decrease.r=[1,0.5]' --out r",
      "gain-region --preset v1-ultimate-bound --set 'parameters.position.x.k=[-1,2]' --out r",
      "gain-region --preset v1-ultimate-bound --set 'conditions=[\"v1-decrease\"]' "
      "--set 'parameters.attitude.roll.beta1=[1,2]' --out r",
      "gain-region --preset v1-ultimate-bound --set position_axis=roll --out r",
  };
  for (const char* args : bad) {
    EXPECT_EQ(run(args), 2) << args << ": " << read("stderr.txt");
    EXPECT_FALSE(fs::exists(dir_ / "r")) << args;
    EXPECT_FALSE(read("stderr.txt").empty()) << args;
  }
}

}  // namespace
