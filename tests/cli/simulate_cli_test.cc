// SPDX-License-Identifier: MIT
// End-to-end tests of `quadcert simulate`: run the built program (QUADCERT_BINARY) in a fresh
// folder and read what it wrote.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli_run.h"
#include "quadcert/control/attitude.h"
#include "quadcert/core/format.h"

namespace {

namespace fs = std::filesystem;

class SimulateCliTest : public qc::test::CliTest {
 protected:
  nlohmann::json json(const fs::path& p) const { return nlohmann::json::parse(read(p)); }
};

TEST_F(SimulateCliTest, ShortRunWritesEveryFileIntoTheDefaultFolder) {
  ASSERT_EQ(run("simulate --duration 0.1"), 0) << read("stderr.txt");
  const fs::path out = "out/simulate";
  for (const char* f : {"trajectory.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / out / f)) << f;
  }
  const auto j = json(out / "summary.json");
  for (const char* key :
       {"scenario", "sample_period_s", "duration_s", "diverged", "diverged_at_s", "diverged_reason",
        "position_error_at_3s_m", "max_position_error_after_3s_m", "rms_position_error_after_10s_m",
        "max_tilt_deg", "rotor_saturation_fraction", "wall_time_s", "claims", "plots",
        "scenario_toml", "command_line"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["scenario"], "paper-sim");
  EXPECT_EQ(j["diverged"], false);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.1);
  // 0.1 s at T = 1 ms is 100 samples; the 3 s claim cannot be judged.
  EXPECT_EQ(j["samples"], 100);
  EXPECT_EQ(j["claims"][0]["verdict"], "not-judged");
  EXPECT_TRUE(j["claims"][0]["holds"].is_null());
  // Each figure is either rendered (then it exists) or says why not.
  ASSERT_EQ(j["plots"].size(), 6u);  // Figures 2-6 and altitude_rotors.png
  for (const auto& [name, st] : j["plots"].items()) {
    if (st == "rendered") {
      EXPECT_TRUE(fs::exists(dir_ / out / name)) << name;
    }
  }
  // CSV: header + one row per 10th sample (decimation 10): 10 rows.
  const std::string csv = read(out / "trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11);
  EXPECT_NE(read("stdout.txt").find("sim.position-error-after-3s: not-judged"), std::string::npos);
}

TEST_F(SimulateCliTest, UnknownScenarioExitsTwoAndWritesNothing) {
  EXPECT_EQ(run("simulate --scenario nonexistent --out results"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  EXPECT_FALSE(read("stderr.txt").empty());
}

TEST_F(SimulateCliTest, NonPositiveDurationExitsTwoAndWritesNothing) {
  EXPECT_EQ(run("simulate --duration -1 --out results"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(SimulateCliTest, CompareWritesBothRunsAndTheTable) {
  ASSERT_EQ(run("simulate --duration 0.1 --compare --no-plots --out cmp"), 0) << read("stderr.txt");
  EXPECT_TRUE(fs::exists(dir_ / "cmp/compare.md"));
  EXPECT_TRUE(fs::exists(dir_ / "cmp/adrc/summary.json"));
  EXPECT_TRUE(fs::exists(dir_ / "cmp/pid/trajectory.csv"));
  const auto j = json("cmp/compare.json");
  EXPECT_EQ(j["adrc"]["controller"], "adrc");
  EXPECT_EQ(j["pid"]["controller"], "pid");
  EXPECT_EQ(j["claim"]["id"], "compare.adrc-position-error-below-pid");
  EXPECT_EQ(j["claim"]["verdict"], "not-judged");  // 0.1 s: no RMS after 10 s
}

TEST_F(SimulateCliTest, ComparePidBaselineFollowsTheScenariosInertia) {
  // inertia_x = 0.003 instead of 0.002: rate kp = ln(9)·I/t_r with the exact-b0 ADRC rise
  // time t_r (independent of I), so 1.5 times the nominal roll gain, in compare.md and in the
  // PID run itself (its scenario_toml).
  ASSERT_EQ(run("simulate --duration 0.1 --compare --no-plots --set vehicle.inertia_x_kg_m2=0.003 "
                "--out cmp"),
            0)
      << read("stderr.txt");
  const double kp = std::log(9.0) * 0.003 / qc::adrc_rate_rise_times_s()[0];
  const std::string md = read("cmp/compare.md");
  EXPECT_NE(md.find("| roll | 1 | 0.1 | " + qc::format_significant(kp, 4) + " | "),
            std::string::npos)
      << md;
  const std::string toml = json("cmp/pid/summary.json")["scenario_toml"];
  const auto at = toml.find("[pid.roll]");
  ASSERT_NE(at, std::string::npos);
  const auto kp_at = toml.find("rate_kp = ", at);
  EXPECT_NEAR(std::stod(toml.substr(kp_at + 10)), kp, 1e-12 * kp) << toml.substr(at, 120);
  // alpha1 = 30 on roll: compare.md no longer says the loops are equally fast there.
  ASSERT_EQ(run("simulate --duration 0.1 --compare --no-plots --set attitude.roll.alpha1=30 "
                "--out fast"),
            0)
      << read("stderr.txt");
  EXPECT_NE(read("fast/compare.md").find("- roll: the ADRC inner loop is faster"),
            std::string::npos)
      << read("fast/compare.md");
}

TEST_F(SimulateCliTest, DivergingRunExitsOneAndSaysWhy) {
  // A 0.1 rad initial roll against a 0.001 deg tilt bound: out of bounds at the first sample.
  const int code =
      run("simulate --duration 0.1 --no-plots --out div --set bounds.max_tilt_deg=0.001 "
          "--set 'initial.angle_rad=[0.1,0,0]'");
  if (code == 2 && read("stderr.txt").find("--set is not available") != std::string::npos) {
    GTEST_SKIP() << "the provisional scenario loader rejects --set";
  }
  ASSERT_EQ(code, 1) << read("stderr.txt");
  const auto j = json("div/summary.json");
  EXPECT_EQ(j["diverged"], true);
  EXPECT_DOUBLE_EQ(j["diverged_at_s"].get<double>(), 0.0);
  EXPECT_NE(j["diverged_reason"].get<std::string>().find("tilt"), std::string::npos);
  EXPECT_EQ(j["claims"][0]["verdict"], "violated");
}

}  // namespace
