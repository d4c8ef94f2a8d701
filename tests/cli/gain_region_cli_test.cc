// SPDX-License-Identifier: MIT
// End-to-end tests of `quadcert gain-region`: run the built program (QUADCERT_BINARY) in a fresh
// folder and read what it wrote.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli_run.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace {

namespace fs = std::filesystem;

using GainRegionCliTest = qc::test::CliTest;

TEST_F(GainRegionCliTest, RecheckWithMpfiAgreesOnEveryPreset) {
  for (const auto& preset : qc::gain_region_preset_names()) {
    // v1-decrease decides each box by a search over states: a small box around Table 1.
    // inner-loop-invariant runs the invariant-set engine per box: a small box around Table 2
    // (certified leaves to recheck) and beyond T = 1.43 ms (falsified ones).
    std::string narrow;
    if (preset == "v1-ultimate-bound") {
      narrow =
          " --set 'parameters.position.x.k=[2.2,2.4]' --set 'parameters.position.x.l=[7,8]' "
          "--set 'parameters.v1_decrease.r=[0.5,2]' --set max_depth=4";
    } else if (preset == "inner-loop-invariant-betas") {
      narrow =
          " --set 'parameters.attitude.roll.beta1=[1380,1420]' --set "
          "'parameters.attitude.roll.beta2=[28500,29500]' --set max_depth=2";
    } else if (preset == "inner-loop-invariant-period") {
      narrow =
          " --set 'parameters.scenario.sample_period_s=[0.0009,0.0011]' --set "
          "'parameters.attitude.roll.delta1=[0.0098,0.0102]' --set max_depth=2";
    }
    const int code =
        run("gain-region --preset " + preset +
            " --set max_depth=12 --set resolution=32 --no-maps --recheck --out r" + narrow);
    EXPECT_TRUE(code == 0 || code == 1) << preset << ": " << read("stderr.txt");
    const std::string out = read("stdout.txt");
    EXPECT_NE(out.find("certified boxes agree"), std::string::npos) << preset << out;
    const auto j = nlohmann::json::parse(read("r/region.json"));
    EXPECT_NE(j["command"].get<std::string>().find(" --recheck"), std::string::npos) << preset;
    EXPECT_NE(read("r/index.html").find("certified boxes agree"), std::string::npos) << preset;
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

TEST_F(GainRegionCliTest, TheReportStatesTheFixedInputsAndCallsOnlyThePapersPointThePapers) {
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --out r"), 1);
  auto j = nlohmann::json::parse(read("r/region.json"));
  const auto& fixed = j["conditions"][0]["fixed_inputs"];  // eso-linear-discrete: T, alpha, δ1
  EXPECT_EQ(fixed["scenario.sample_period_s"], 0.001) << fixed;
  EXPECT_EQ(fixed["attitude.roll.delta1"], 0.01) << fixed;
  EXPECT_EQ(fixed["attitude.roll.eso_alpha"], 0.5) << fixed;
  EXPECT_TRUE(j["conditions"][1]["fixed_inputs"].empty());  // reads only β1, β2: the box
  EXPECT_EQ(j["conditions"][0]["reference"]["is_papers"], true);
  EXPECT_NE(read("stdout.txt").find("paper's point: certified"), std::string::npos);
  const std::string html = read("r/index.html");
  EXPECT_NE(html.find("<code>scenario.sample_period_s</code> = 0.001"), std::string::npos);
  EXPECT_NE(html.find("<code>attitude.roll.delta1</code> = 0.01"), std::string::npos);

  // A user's own point is the reference point under every condition.
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --set "
                "reference.attitude.roll.beta1=1000 --out r"),
            1);
  std::string out = read("stdout.txt");
  EXPECT_EQ(out.find("paper's point"), std::string::npos) << out;
  EXPECT_NE(out.find("eso-condition: certified 8.594 %"), std::string::npos) << out;
  j = nlohmann::json::parse(read("r/region.json"));
  EXPECT_EQ(j["conditions"][0]["reference"]["is_papers"], false);
  EXPECT_EQ(j["conditions"][1]["reference"]["is_papers"], false);
  EXPECT_EQ(read("r/index.html").find("(paper's point)"), std::string::npos);
  // Its replay line sets the reference beta1 once: the run's own --set is not repeated.
  const std::string replay = j["conditions"][0]["reference"]["replay"].get<std::string>();
  EXPECT_EQ(replay.find("reference.attitude.roll.beta1"),
            replay.rfind("reference.attitude.roll.beta1"))
      << replay;
  EXPECT_NE(replay.find("--set reference.attitude.roll.beta1=1000"), std::string::npos) << replay;
  EXPECT_NE(replay.find("--set max_depth=8"), std::string::npos) << replay;
  // The paper's gains at another delta1: not the paper's point for the condition reading
  // delta1, still the paper's for the one reading only beta1, beta2.
  EXPECT_EQ(run("gain-region --preset eso-gains --set max_depth=8 --no-maps --set "
                "values.attitude.roll.delta1=0.005 --out r"),
            1);
  out = read("stdout.txt");
  EXPECT_NE(out.find("; reference point: certified\neso-condition"), std::string::npos) << out;
  EXPECT_NE(out.find("; paper's point: falsified\n"), std::string::npos) << out;
  j = nlohmann::json::parse(read("r/region.json"));
  EXPECT_EQ(j["conditions"][0]["reference"]["is_papers"], false);
  EXPECT_EQ(j["conditions"][1]["reference"]["is_papers"], true);
}

TEST_F(GainRegionCliTest, ARangeSimulateWouldRejectIsBadInputNamingKeyRangeAndRule) {
  EXPECT_EQ(run("gain-region --preset eso-gains --set 'parameters.attitude.roll.beta1=[-100,1000]'"
                " --no-maps --out r"),
            2);
  const std::string err = read("stderr.txt");
  EXPECT_NE(err.find("parameters.attitude.roll.beta1: range [-100, 1000]"), std::string::npos)
      << err;
  EXPECT_NE(err.find("attitude.roll.beta1 = -100: must be finite and > 0"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir_ / "r"));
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
      "gain-region --preset eso-gains --set min_relative_width=0 --out r",
      "gain-region --preset eso-gains --set min_relative_width=2 --out r",
      "gain-region --preset position-gains --set values.position_saturation.max_tilt_deg=95 "
      "--out r",
      "gain-region --preset position-gains --set "
      "'parameters.position_saturation.max_tilt_deg=[0,60]' --out r",
      "gain-region --preset position-gains --set "
      "values.position_saturation.reference_accel_xy_m_s2=-1 --out r",
      "gain-region --preset position-gains --set 'parameters.position.z.m=[-1,8]' --out r",
      "gain-region --preset position-gains --set 'parameters.attitude.roll.beta1=[1,2]' --out r",
      "gain-region --preset position-gains --set 'conditions=[\"performance\"]' --out r",
      "gain-region --preset position-gains --set performance.metric=max_tilt_deg --out r",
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

TEST_F(GainRegionCliTest, ThePapersGainsAreFullyActuatedButTiltBeyondSixtyDegrees) {
  // inf(τ3 + g) = 9.81 - 5.5π/2 > 0; largest tilt atan(√2(5.5π/2 + 0.2)/(9.81 - 5.5π/2)) > 60°.
  EXPECT_EQ(run("gain-region --preset position-gains --set max_depth=10 --no-maps --out r"), 1);
  const auto j = nlohmann::json::parse(read("r/region.json"));
  const auto& ref = j["conditions"][0]["reference"];
  EXPECT_EQ(ref["verdict"], "falsified");
  EXPECT_NEAR(ref["margins"][0].get<double>(), 9.81 - 5.5 * M_PI / 2.0, 1e-9);
  EXPECT_LT(ref["margins"][1].get<double>(), 0.0);
}

/// A performance config: max_tilt_deg of a short paper-sim run against a bound, on a 2 × 1 grid
/// of the x gain m (both runs fly the first 0.3 s of the circle: tilts of a few degrees).
void write_performance_config(const fs::path& path, double bound) {
  std::ofstream(path) << "scenario = \"paper-sim\"\n"
                         "scenario_set = [\"scenario.duration_s=0.3\"]\n"
                         "conditions = [\"performance\"]\n"
                         "[parameters]\n\"position.x.m\" = [4.0, 6.0]\n"
                         "[performance]\nmetric = \"max_tilt_deg\"\nbound = "
                      << bound << "\nsamples_per_axis = 2\nmax_simulations = 4\n";
}

TEST_F(GainRegionCliTest, PerformanceHoldsOnSamplesOrIsFalsifiedNeverCertified) {
  write_performance_config(dir_ / "ok.toml", 89.0);
  EXPECT_EQ(run("gain-region --config ok.toml --no-maps --out r"), 0) << read("stderr.txt");
  auto j = nlohmann::json::parse(read("r/region.json"));
  EXPECT_EQ(j["conditions"][0]["summary"]["samples"], 2.0);
  EXPECT_EQ(j["conditions"][0]["fractions"]["certified"], 0.0);
  EXPECT_EQ(j["conditions"][0]["reference"]["verdict"], "holds-on-samples");
  EXPECT_NE(read("stdout.txt").find("holds-on-samples"), std::string::npos);
  // A bound below any tilt (the run starts level and must tilt to follow the circle).
  write_performance_config(dir_ / "bad.toml", 0.0);
  EXPECT_EQ(run("gain-region --config bad.toml --no-maps --out r2"), 1);
  j = nlohmann::json::parse(read("r2/region.json"));
  EXPECT_EQ(j["conditions"][0]["reference"]["verdict"], "falsified");
  EXPECT_EQ(j["conditions"][0]["summary"]["violations"], 2.0);
  EXPECT_FALSE(j["conditions"][0]["counterexamples"].empty());
  // More samples than allowed: exit 2, nothing written.
  EXPECT_EQ(run("gain-region --config ok.toml --set performance.samples_per_axis=5 --out r3"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "r3"));
  EXPECT_NE(read("stderr.txt").find("performance.max_simulations"), std::string::npos);
}

}  // namespace
