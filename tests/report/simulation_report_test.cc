// SPDX-License-Identifier: MIT
#include "quadcert/report/simulation_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "quadcert/report/simulation_figures.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SimulationResult hand_made_result() {
  SimulationResult r;
  r.simulated_s = 40.0;
  r.metrics.samples = 40000;
  r.metrics.max_xy_axis_error_after_3s_m = 0.03;  // above the paper's 0.02 m: violated
  r.metrics.min_vertical_accel_command_m_s2 = 8.0;
  r.metrics.max_target_tilt_deg = 10.0;
  for (int k = 0; k < 4; ++k) {
    SampleRecord s;
    s.t_s = 10.0 * k;
    r.log.push_back(s);
  }
  return r;
}

TEST(SimulationReportTest, WritesCsvAndSummaryAndReportsSkippedPlots) {
  const fs::path dir = fs::temp_directory_path() / ("qc_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Scenario s = paper_sim_scenario();
  const SimulationResult r = hand_made_result();
  RunReportOptions o;
  o.out_dir = dir / "nested";
  o.render_plots = false;
  o.command_line = "quadcert simulate --no-plots";
  const RunReport rep = write_run_report(s, r, o);
  ASSERT_TRUE(fs::exists(o.out_dir / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(o.out_dir / "summary.json"));
  EXPECT_FALSE(fs::exists(o.out_dir / "fig2_xy_path.png"));
  // Header + one line per record.
  const std::string csv = read(o.out_dir / "trajectory.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(r.log.size()));
  const Json j = Json::parse(read(o.out_dir / "summary.json"));
  EXPECT_EQ(j, rep.summary);
  EXPECT_EQ(j["command_line"], "quadcert simulate --no-plots");
  ASSERT_EQ(j["plots"].size(), simulation_figure_names().size());  // Figures 2-6, altitude
  for (const auto& [name, st] : j["plots"].items()) EXPECT_EQ(st, "skipped: --no-plots") << name;
  ASSERT_EQ(rep.claims.size(), 2u);
  EXPECT_EQ(rep.claims[0].verdict, Verdict::kViolated);

  const std::string text = run_report_text(s, r, rep);
  EXPECT_NE(text.find("sim.position-error-after-3s: violated"), std::string::npos);
  EXPECT_NE(text.find("sim.fully-actuated: holds"), std::string::npos);
  EXPECT_NE(text.find(o.out_dir.string()), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qc
