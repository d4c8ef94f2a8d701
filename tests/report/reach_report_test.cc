// SPDX-License-Identifier: MIT
#include "quadcert/report/reach_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/cli_run.h"
#include "../support/html_check.h"
#include "quadcert/report/gnuplot.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A short run (Δ = 0.1, 1 s, a user requirement on w and the height ceiling) and its outputs.
class ReachReportTest : public ::testing::Test {
 protected:
  ReachReportTest() {
    run_.options.delta = 0.1;
    run_.options.flowpipe.horizon_s = 1.0;
    run_.options.simulations = 5;
    ReachRequirement ceiling = arch_quad_specification()[0];
    ceiling.to_s = 1.0;
    ReachRequirement w;
    w.name = "w-small";
    w.output = 5;
    w.above = -0.05;
    w.below = 0.05;
    run_.options.requirements = {ceiling, w};
    run_.result = reach_arch_quad(run_.options);
  }
  ArchQuadRun run_;
  test::TempDir temp_{"qc_reach_report_"};
  fs::path dir_ = temp_.path();
};

// reach.json restates the specification and each verdict with its slack; the CSV has one row per
// step and the enclosure of every state beside the simulations' range.
TEST_F(ReachReportTest, JsonAndCsvCarryTheVerdictsAndEveryState) {
  const ReachOutputs out = write_reach_outputs({run_}, "quadcert reach --test", dir_, false);
  const auto j = nlohmann::json::parse(read_file(dir_ / "reach.json"));
  EXPECT_EQ(j["command"], "quadcert reach --test");
  ASSERT_EQ(j["settings"]["specification"].size(), 2u);
  EXPECT_EQ(j["settings"]["specification"][1]["requirement"],
            "x6 in (-0.05, 0.05) m/s on [0, end] s");
  const auto& reqs = j["runs"][0]["requirements"];
  ASSERT_EQ(reqs.size(), 2u);
  EXPECT_EQ(reqs[0]["verdict"], to_string(run_.result.requirements[0].verdict));
  EXPECT_EQ(reqs[1]["verdict"], "falsified");  // w leaves ±0.05 m/s within 1 s
  EXPECT_TRUE(reqs[1]["witness"]["validated_by_flowpipe"].get<bool>());
  EXPECT_EQ(j["runs"][0]["per_step"]["outputs"]["x6"]["lo"].size(), 100u);
  const std::string csv = read_file(dir_ / "flowpipe-delta-0.1.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("x12_sim_hi"), csv.find('\n') - 10);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 101);
  EXPECT_NE(std::find(out.files.begin(), out.files.end(), "index.html"), out.files.end());
}

// index.html names every requirement with its verdict and embeds one decodable PNG per bounded
// state; headless Chromium loads them all.
TEST_F(ReachReportTest, IndexHtmlIsSelfContainedAndLoadsInChromium) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const ReachOutputs out = write_reach_outputs({run_}, "quadcert reach --test", dir_, true);
  EXPECT_TRUE(out.plot_errors.empty());
  const std::string html = read_file(dir_ / "index.html");
  EXPECT_NE(html.find("w-small: x6 in (-0.05, 0.05) m/s on [0, end] s"), std::string::npos);
  EXPECT_NE(html.find("class=\"falsified\">falsified"), std::string::npos);
  EXPECT_EQ(test::embedded_png_count(html), 2);  // x3 and x6
  if (!test::chromium_available()) {
    GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh installs it)";
  }
  EXPECT_NE(test::chromium_dom_after_load(html, dir_).find("<title>loaded 2 of 2</title>"),
            std::string::npos);
}

}  // namespace
}  // namespace qc
