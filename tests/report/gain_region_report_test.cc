// SPDX-License-Identifier: MIT
#include "quadcert/report/gain_region_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/html_check.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class GainRegionReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("qc_gain_region_report_" + std::string(info->name()) + "_" +
                                        std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  GainRegionResult small_run() const {
    GainRegionOptions o = gain_region_preset("eso-gains", {"max_depth=10", "resolution=16"});
    o.threads = 2;
    return run_gain_region(o);
  }
  fs::path dir_;
};

TEST_F(GainRegionReportTest, RegionJsonHasFractionsSummingToOneAndThePapersPoint) {
  const GainRegionResult r = small_run();
  write_gain_region_report(
      r,
      {"quadcert gain-region --preset eso-gains", "quadcert gain-region --preset eso-gains", false},
      dir_);
  const auto j = nlohmann::json::parse(read_file(dir_ / "region.json"));
  EXPECT_EQ(j["config_hash"].get<std::string>().size(), 16u);
  ASSERT_EQ(j["conditions"].size(), 2u);
  for (const auto& c : j["conditions"]) {
    const double sum = c["fractions"]["certified"].get<double>() +
                       c["fractions"]["falsified"].get<double>() +
                       c["fractions"]["undecided"].get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_TRUE(c.contains("reference"));
  }
  // Table 2 roll at 1 ms: linear-region stable, but β2 < ¾β1².
  EXPECT_EQ(j["conditions"][0]["reference"]["verdict"], "certified");
  EXPECT_EQ(j["conditions"][1]["reference"]["verdict"], "falsified");
}

TEST_F(GainRegionReportTest, TheHashChangesWithTheConfigurationButNotTheThreads) {
  GainRegionOptions a = gain_region_preset("eso-gains");
  GainRegionOptions b = a;
  b.threads = 7;
  EXPECT_EQ(gain_region_config_hash(a), gain_region_config_hash(b));
  b.max_depth = 3;
  EXPECT_NE(gain_region_config_hash(a), gain_region_config_hash(b));
}

TEST_F(GainRegionReportTest, MapScriptMarksTheReferencePointAndStatesTheFixedValues) {
  const GainRegionResult r = small_run();
  const std::string gp = gain_region_map_script(r, 0, "leaves.dat");  // eso-linear-discrete
  // The marker at Table 2's roll gains, named with its coordinates in the key.
  EXPECT_NE(gp.find("'+' using (1400):(29000) every ::0::0 with points pt 7"), std::string::npos)
      << gp;
  EXPECT_NE(gp.find("title \"paper's point (1400, 29000)\""), std::string::npos) << gp;
  // The title states T, alpha and delta1, the values the condition read besides the box.
  const std::string title =
      gp.substr(gp.find("set title"), gp.find('\n', gp.find("set title")) - gp.find("set title"));
  EXPECT_NE(title.find("fixed values: scenario.sample_period_s = 0.001"), std::string::npos)
      << title;
  EXPECT_NE(title.find("attitude.roll.delta1 = 0.01"), std::string::npos) << title;
  EXPECT_NE(gp.find("set xlabel \"attitude.roll.beta1 [1/s]\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("'leaves.dat'"), std::string::npos) << gp;
}

TEST_F(GainRegionReportTest, MapScriptOfAThreeDimensionalBoxStatesItsSlice) {
  // v1-ultimate-bound: k x l x r, mapped at the reference point's r = 1.
  GainRegionOptions o = gain_region_preset("v1-ultimate-bound", {"max_depth=4"});
  o.threads = 2;
  const GainRegionResult r = run_gain_region(o);
  const std::string gp = gain_region_map_script(r, 0, "leaves.dat");
  EXPECT_NE(gp.find("slice at v1_decrease.r = 1 ["), std::string::npos) << gp;
  EXPECT_NE(gp.find("v1_decrease.d_bound_m_s2 = 0.25"), std::string::npos) << gp;
  EXPECT_NE(gp.find("with points pt 7"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel \"position.x.l [s/m]\""), std::string::npos) << gp;
}

TEST_F(GainRegionReportTest, MapOfASimulatedConditionShowsHoldsOnSamplesNotUndecidedAndUnits) {
  // performance over k, l (2 x 2 samples of 1 s runs): its keys get the units the gains are
  // declared with, and its cells hold on samples or are falsified, never certified.
  GainRegionOptions o = parse_gain_region_config(
      "scenario = \"paper-sim\"\nscenario_set = [\"scenario.duration_s=1\"]\n"
      "conditions = [\"performance\"]\n[parameters]\n\"position.x.k\" = [1.0, 17.0]\n"
      "\"position.x.l\" = [1.0, 9.0]\n[performance]\nmetric = \"max_tilt_deg\"\n"
      "bound = 30\nsamples_per_axis = 2\nmax_simulations = 4\n",
      "perf.toml");
  o.threads = 2;
  const GainRegionResult r = run_gain_region(o);
  ASSERT_EQ(r.regions.size(), 1u);
  bool any_holds = false;
  for (const auto& leaf : r.regions[0].leaves)
    any_holds = any_holds || leaf.decision.verdict == Verdict::kHoldsOnSamples;
  ASSERT_TRUE(any_holds);
  const std::string gp = gain_region_map_script(r, 0, "leaves.dat");
  EXPECT_NE(gp.find("set xlabel \"position.x.k [1/m]\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel \"position.x.l [s/m]\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("title 'holds on samples'"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("title 'certified'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("fixed values: every other key of the scenario of perf.toml"),
            std::string::npos)
      << gp;
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  write_gain_region_report(r, {"quadcert gain-region --config perf.toml", "", true}, dir_);
  EXPECT_TRUE(fs::exists(dir_ / "map-performance.png"));
  // The leaves' data file was temporary: nothing but the reports is left.
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "region.json" || name == "index.html" || name == "map-performance.png")
        << name;
  }
}

TEST_F(GainRegionReportTest, IndexHtmlEmbedsDecodablePngsAndRendersInHeadlessChromium) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const GainRegionResult r = small_run();
  write_gain_region_report(
      r,
      {"quadcert gain-region --preset eso-gains", "quadcert gain-region --preset eso-gains", true},
      dir_);
  const std::string html = read_file(dir_ / "index.html");
  EXPECT_EQ(test::embedded_png_count(html), 2);  // one map per condition
  if (!test::chromium_available()) {
    GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh installs it)";
  }
  EXPECT_NE(test::chromium_dom_after_load(html, dir_).find("<title>loaded 2 of 2</title>"),
            std::string::npos);
  const std::string flags = test::chromium_flags(dir_);
  const fs::path shot = dir_ / "screenshot.png";
  const std::string screenshot =
      "timeout 60 chromium " + flags + " --window-size=1000,1400 --screenshot='" + shot.string() +
      "' 'file://" + (dir_ / "index.html").string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(screenshot.c_str()), 0);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 10000u);  // a rendered page, not a blank one
  // Keep the screenshot beside the test binary's working folder for a person to look at.
  std::error_code ec;
  fs::copy_file(shot, fs::current_path() / "gain_region_report_screenshot.png",
                fs::copy_options::overwrite_existing, ec);
}

}  // namespace
}  // namespace qc
