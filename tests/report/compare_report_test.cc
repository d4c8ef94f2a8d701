// SPDX-License-Identifier: MIT
#include "report/compare_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace qc {
namespace {

namespace fs = std::filesystem;

SimulationResult run(double max_xy, double rms10) {
  SimulationResult r;
  r.simulated_s = 40.0;
  r.metrics.samples = 40000;
  r.metrics.max_xy_axis_error_after_3s_m = max_xy;
  r.metrics.rms_position_error_after_10s_m = rms10;
  r.metrics.min_vertical_accel_command_m_s2 = 9.0;
  return r;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(CompareReportTest, TableListsBothRunsAndTheirRatio) {
  const Scenario s = paper_sim_scenario();
  const auto rep =
      make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), Json{{"a", 1}}, Json{{"p", 2}});
  EXPECT_EQ(rep.claim.verdict, Verdict::kHolds);
  EXPECT_TRUE(contains(rep.markdown, "| metric | unit | ADRC | PID | ratio ADRC/PID |"));
  // 0.01 / 0.04 = 0.25, 0.005 / 0.02 = 0.25.
  EXPECT_TRUE(contains(rep.markdown, "| max_xy_axis_error_after_3s | m | 0.01 | 0.04 | 0.25 |"));
  EXPECT_TRUE(contains(rep.markdown, "| rms_position_error_after_10s | m | 0.005 | 0.02 | 0.25 |"));
  EXPECT_TRUE(contains(rep.markdown, "compare.adrc-position-error-below-pid**: holds"));
  EXPECT_TRUE(contains(rep.markdown, "default_pid_params()"));
  EXPECT_TRUE(contains(rep.markdown, "The angle loops are identical"));
  EXPECT_EQ(rep.json["claim"]["verdict"], "holds");
  EXPECT_EQ(rep.json["adrc"]["a"], 1);
  EXPECT_EQ(rep.json["pid"]["p"], 2);
}

TEST(CompareReportTest, SaysWhenTheAngleLoopsDiffer) {
  Scenario s = paper_sim_scenario();
  s.pid[0].angle.kp *= 2.0;
  const auto rep = make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), {}, {});
  EXPECT_TRUE(contains(rep.markdown, "NOT identical"));
  EXPECT_TRUE(contains(rep.markdown, "differ from the project's defaults"));
}

TEST(CompareReportTest, UndefinedValuesAndDivergenceAreShown) {
  SimulationResult pid = run(0.04, std::nan(""));
  pid.diverged = true;
  pid.diverged_at_s = 7.5;
  pid.diverged_reason = "tilt too large";
  const auto rep = make_compare_report(paper_sim_scenario(), run(0.01, 0.005), pid, {}, {});
  EXPECT_TRUE(contains(rep.markdown, "| rms_position_error_after_10s | m | 0.005 | n/a | n/a |"));
  EXPECT_TRUE(contains(rep.markdown, "yes, at 7.5 s: tilt too large"));
}

TEST(CompareReportTest, WritesMarkdownAndJson) {
  const fs::path dir = fs::temp_directory_path() / ("qc_compare_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto rep =
      write_compare_report(dir, paper_sim_scenario(), run(0.05, 0.03), run(0.04, 0.02), {}, {});
  EXPECT_EQ(rep.claim.verdict, Verdict::kViolated);
  EXPECT_TRUE(fs::exists(dir / "compare.md"));
  EXPECT_TRUE(fs::exists(dir / "compare.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace qc
