// SPDX-License-Identifier: MIT
#include "quadcert/report/compare_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "quadcert/core/format.h"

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

TEST(CompareReportTest, PidBaselineFollowsTheInertiaPerAxis) {
  Scenario s = paper_sim_scenario();
  s.vehicle.inertia_kg_m2[0] = 0.003;
  s.pid[2].rate_kp = 0.05;  // yaw: tuned by the scenario itself, kept
  const auto p = pid_baseline_for(s);
  const auto nominal = default_pid_params();
  // rate kp = ln(9)·I/t_r with the exact-b0 ADRC rise time t_r, which does not depend on I:
  // 1.5 times the nominal roll gain for I = 0.003 instead of 0.002; ki = kp·(kp/I)/30.
  const double t_r = adrc_rate_rise_times_s()[0];
  const double kp = std::log(9.0) * 0.003 / t_r;
  EXPECT_NEAR(p[0].rate_kp, kp, 1e-15);
  EXPECT_NEAR(p[0].rate_kp, 1.5 * nominal[0].rate_kp, 1e-15);
  EXPECT_NEAR(p[0].rate_ki, kp * (kp / 0.003) / kPidIntegralCornerRatio, 1e-15);
  EXPECT_EQ(p[0].rate_kd, 0.0);
  EXPECT_EQ(p[0].angle.kp, nominal[0].angle.kp);
  EXPECT_EQ(p[1], nominal[1]);  // pitch: nominal inertia, nominal tuning
  EXPECT_EQ(p[2], s.pid[2]);    // yaw: the scenario's own gains
  // compare.md prints the gain it ran with, and calls the tuned gains the defaults.
  s = paper_sim_scenario();
  s.vehicle.inertia_kg_m2[0] = 0.003;
  s.pid = pid_baseline_for(s);
  const auto rep = make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), {}, {});
  EXPECT_TRUE(contains(rep.markdown, "| roll | 1 | 0.1 | " + format_significant(kp, 4) + " | "))
      << rep.markdown;
  EXPECT_TRUE(contains(rep.markdown, "These are the project's defaults")) << rep.markdown;
  EXPECT_TRUE(contains(rep.markdown, "(`vehicle.inertia_*_kg_m2`: 0.003, 0.002, 0.0035 kg m^2)"))
      << rep.markdown;
}

/// The "- AXIS: ..." line of the Inner-loop speed section.
std::string speed_words(const std::string& markdown, const std::string& axis) {
  const auto at = markdown.find("\n- " + axis + ": ");
  if (at == std::string::npos) return "";
  return markdown.substr(at + 1, markdown.find('\n', at + 1) - at - 1);
}

TEST(CompareReportTest, LoopSpeedWordsFollowThePrintedGains) {
  // The paper's gains with the default tuning: the PID is tuned to the ADRC's rise time.
  Scenario s = paper_sim_scenario();
  auto rep = make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), {}, {});
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    EXPECT_TRUE(contains(speed_words(rep.markdown, axis), "equally fast")) << rep.markdown;
  }
  EXPECT_FALSE(contains(rep.markdown, "so that the two inner loops are equally fast"));
  // alpha1 doubled (15 -> 30): the ADRC rise time 2(sqrt(0.9) - sqrt(0.1))/alpha1
  // (AttitudeTest) halves, 0.084 -> 0.042 s, against the PID's unchanged one (within 20 % of
  // 0.084 s): the ADRC loop is faster by more than the tolerance; pitch and yaw unchanged.
  s.adrc[0].nlsef.alpha1 = 30.0;
  rep = make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), {}, {});
  EXPECT_TRUE(contains(speed_words(rep.markdown, "roll"), "the ADRC inner loop is faster"))
      << rep.markdown;
  EXPECT_TRUE(contains(speed_words(rep.markdown, "pitch"), "equally fast")) << rep.markdown;
  EXPECT_TRUE(contains(rep.markdown, "| roll | 0.002 | 500 | 1400 | 2.9e+04 | 30 | "))
      << rep.markdown;
  // PID rate kp four times larger: its first-order rise time ln(9)·I/K is a quarter.
  s = paper_sim_scenario();
  s.pid[1].rate_kp *= 4.0;
  rep = make_compare_report(s, run(0.01, 0.005), run(0.04, 0.02), {}, {});
  EXPECT_TRUE(contains(speed_words(rep.markdown, "pitch"), "the PID inner loop is faster"))
      << rep.markdown;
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
