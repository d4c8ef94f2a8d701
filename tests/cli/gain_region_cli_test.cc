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
    const int code = run("gain-region --preset " + preset +
                         " --set max_depth=12 --set resolution=32 --no-maps --recheck --out r");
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
  };
  for (const char* args : bad) {
    EXPECT_EQ(run(args), 2) << args << ": " << read("stderr.txt");
    EXPECT_FALSE(fs::exists(dir_ / "r")) << args;
    EXPECT_FALSE(read("stderr.txt").empty()) << args;
  }
}

}  // namespace
