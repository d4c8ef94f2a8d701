// SPDX-License-Identifier: MIT
#include "quadcert/report/summary_json.h"

#include <gtest/gtest.h>

#include <limits>

namespace qc {
namespace {

SimulationResult short_result() {
  SimulationResult r;  // metrics default: after-3s/10s metrics NaN, min vertical +inf
  r.simulated_s = 0.1;
  r.wall_time_s = 0.002;
  r.metrics.samples = 100;
  r.metrics.max_tilt_deg = 1.5;
  r.metrics.min_vertical_accel_command_m_s2 = 9.81;  // hover: tau3 = 0
  return r;
}

TEST(SummaryJsonTest, HasEveryDocumentedKey) {
  const Scenario s = paper_sim_scenario();
  const SimulationResult r = short_result();
  const Json j = summary_json(s, r, single_run_claims(r), {"quadcert simulate", std::nullopt});
  for (const char* key : {"scenario",
                          "sample_period_s",
                          "duration_s",
                          "diverged",
                          "diverged_at_s",
                          "diverged_reason",
                          "position_error_at_3s_m",
                          "max_position_error_after_3s_m",
                          "rms_position_error_after_10s_m",
                          "max_tilt_deg",
                          "rotor_saturation_fraction",
                          "wall_time_s",
                          "claims",
                          "controller",
                          "seed",
                          "simulated_s",
                          "max_xy_axis_error_after_3s_m",
                          "max_target_tilt_deg",
                          "min_vertical_accel_command_m_s2",
                          "axes",
                          "rms_accel_error_m_s2",
                          "quadcert_version",
                          "command_line",
                          "scenario_toml"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    ASSERT_TRUE(j["axes"].contains(axis)) << axis;
    for (const char* key :
         {"rms_angle_error_rad", "rms_eso_error_after_1s", "max_abs_f", "rms_torque_Nm"}) {
      EXPECT_TRUE(j["axes"][axis].contains(key)) << axis << "." << key;
    }
  }
  EXPECT_EQ(j["scenario"], "paper-sim");
  EXPECT_EQ(j["controller"], "adrc");
  EXPECT_EQ(j["command_line"], "quadcert simulate");
  EXPECT_DOUBLE_EQ(j["sample_period_s"].get<double>(), 0.001);
  EXPECT_FALSE(j.contains("plots"));  // no plots given
}

TEST(SummaryJsonTest, UndefinedMetricsAreNull) {
  SimulationResult r = short_result();
  r.metrics.min_vertical_accel_command_m_s2 = std::numeric_limits<double>::infinity();
  const Json j = summary_json(paper_sim_scenario(), r, {}, {});
  EXPECT_TRUE(j["position_error_at_3s_m"].is_null());
  EXPECT_TRUE(j["rms_position_error_after_10s_m"].is_null());
  EXPECT_TRUE(j["min_vertical_accel_command_m_s2"].is_null());  // +inf
  EXPECT_DOUBLE_EQ(j["max_tilt_deg"].get<double>(), 1.5);
  EXPECT_TRUE(json_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(json_number(-std::numeric_limits<double>::infinity()).is_null());
}

TEST(SummaryJsonTest, DivergedFieldsAreNullUnlessTheRunDiverged) {
  SimulationResult r = short_result();
  Json j = summary_json(paper_sim_scenario(), r, {}, {});
  EXPECT_EQ(j["diverged"], false);
  EXPECT_TRUE(j["diverged_at_s"].is_null());
  EXPECT_TRUE(j["diverged_reason"].is_null());
  r.diverged = true;
  r.diverged_at_s = 0.05;
  r.diverged_reason = "tilt 1 deg exceeds bounds.max_tilt_deg";
  j = summary_json(paper_sim_scenario(), r, {}, {});
  EXPECT_EQ(j["diverged"], true);
  EXPECT_DOUBLE_EQ(j["diverged_at_s"].get<double>(), 0.05);
  EXPECT_EQ(j["diverged_reason"], "tilt 1 deg exceeds bounds.max_tilt_deg");
}

TEST(SummaryJsonTest, TheFirstCauseAndTheStoppingSampleAreWritten) {
  SimulationResult r = short_result();
  Json j = summary_json(paper_sim_scenario(), r, {}, {});
  EXPECT_TRUE(j["diverged_cause"].is_null());
  EXPECT_TRUE(j["stopped_at_sample"].is_null());
  r.diverged = true;
  r.diverged_at_s = 0.132;
  r.stopped_at_sample = 66;
  r.divergence.cause = "observer-rate";
  r.divergence.axis = 0;
  r.divergence.value = 1462.8;
  r.divergence.bound = 1000.0;
  r.diverged_reason = r.divergence.reason = "roll ESO z1 1462.8 rad/s exceeds ...";
  j = summary_json(paper_sim_scenario(), r, {}, {});
  EXPECT_EQ(j["diverged_cause"], "observer-rate");
  EXPECT_EQ(j["diverged_axis"], "roll");
  EXPECT_DOUBLE_EQ(j["diverged_value"].get<double>(), 1462.8);
  EXPECT_DOUBLE_EQ(j["diverged_bound"].get<double>(), 1000.0);
  EXPECT_EQ(j["stopped_at_sample"], 66);
  EXPECT_DOUBLE_EQ(j["stopped_at_s"].get<double>(), 0.132);
}

TEST(SummaryJsonTest, ClaimsCarryVerdictAndNullHoldsWhenNotJudged) {
  const SimulationResult r = short_result();  // 0.1 s: position claim not judged
  const Json j = summary_json(paper_sim_scenario(), r, single_run_claims(r), {});
  ASSERT_EQ(j["claims"].size(), 2u);
  const Json& c = j["claims"][0];
  EXPECT_EQ(c["id"], "sim.position-error-after-3s");
  EXPECT_EQ(c["verdict"], "not-judged");
  EXPECT_TRUE(c["holds"].is_null());
  EXPECT_EQ(c["shown"], false);
  EXPECT_FALSE(c["reason"].get<std::string>().empty());
  EXPECT_TRUE(c["value"].is_null());
  EXPECT_DOUBLE_EQ(c["threshold"].get<double>(), 0.02);
  for (const char* key :
       {"id", "statement", "verdict", "holds", "value", "threshold", "unit", "detail"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  const Json& f = j["claims"][1];
  EXPECT_EQ(f["verdict"], "holds");  // max target tilt 0 < 90 deg, min(tau3 + g) = 9.81 > 0
  EXPECT_EQ(f["holds"], true);
}

TEST(SummaryJsonTest, PlotsAreListedWhenGiven) {
  SummaryContext ctx;
  ctx.plots = std::map<std::string, std::string>{{"fig2_xy_path.png", "rendered"},
                                                 {"fig3_position.png", "not rendered: x"}};
  const Json j = summary_json(paper_sim_scenario(), short_result(), {}, ctx);
  ASSERT_TRUE(j.contains("plots"));
  EXPECT_EQ(j["plots"]["fig2_xy_path.png"], "rendered");
  EXPECT_EQ(j["plots"]["fig3_position.png"], "not rendered: x");
}

TEST(SummaryJsonTest, TextParsesBackToTheSameObject) {
  const SimulationResult r = short_result();
  const Json j = summary_json(paper_sim_scenario(), r, single_run_claims(r), {});
  const std::string text = summary_json_text(j);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(Json::parse(text), j);
}

}  // namespace
}  // namespace qc
