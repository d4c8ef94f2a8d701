// SPDX-License-Identifier: MIT
#include "quadcert/sim/claims.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace qc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A finished, non-diverged 40 s run whose xy error after 3 s is `err` [m].
SimulationResult run_with_xy_error(double err) {
  SimulationResult r;
  r.simulated_s = 40.0;
  r.metrics.samples = 40000;
  r.metrics.max_xy_axis_error_after_3s_m = err;
  r.metrics.rms_position_error_after_10s_m = err / 2.0;
  r.metrics.max_target_tilt_deg = 20.0;
  r.metrics.min_vertical_accel_command_m_s2 = 5.0;
  return r;
}

TEST(ClaimsTest, VerdictNamesAreTheOneVocabulary) {
  EXPECT_EQ(std::string(to_string(Verdict::kHolds)), "holds");
  EXPECT_EQ(std::string(to_string(Verdict::kViolated)), "violated");
  EXPECT_EQ(std::string(to_string(Verdict::kNotJudged)), "not-judged");
}

TEST(ClaimsTest, AHoldingClaimCarriesItsNamedThresholdAndMargin) {
  const Claim c = position_error_claim(run_with_xy_error(0.015));
  EXPECT_EQ(c.verdict, Verdict::kHolds);
  EXPECT_NEAR(c.margin, 0.005, 1e-15);
  EXPECT_FALSE(c.threshold_name.empty());
}

TEST(ClaimsTest, PositionErrorExactlyAtTheBoundHolds) {
  // "no more than 0.02 m": the bound itself is allowed.
  const Claim c = position_error_claim(run_with_xy_error(0.02));
  EXPECT_EQ(c.id, "sim.position-error-after-3s");
  EXPECT_EQ(c.verdict, Verdict::kHolds);
  EXPECT_EQ(c.holds(), std::optional<bool>(true));
  EXPECT_DOUBLE_EQ(c.value, 0.02);
  EXPECT_DOUBLE_EQ(c.threshold, 0.02);
  EXPECT_EQ(c.unit, "m");
}

TEST(ClaimsTest, PositionErrorAboveTheBoundIsViolated) {
  const Claim c = position_error_claim(run_with_xy_error(0.0201));
  EXPECT_EQ(c.verdict, Verdict::kViolated);
  EXPECT_EQ(c.holds(), std::optional<bool>(false));
}

TEST(ClaimsTest, RunShorterThanThreeSecondsIsNotJudged) {
  SimulationResult r = run_with_xy_error(kNaN);  // no sample at or after 3 s
  r.simulated_s = 2.5;
  const Claim c = position_error_claim(r);
  EXPECT_EQ(c.verdict, Verdict::kNotJudged);
  EXPECT_FALSE(c.holds().has_value());
  EXPECT_FALSE(c.reason.empty());
}

TEST(ClaimsTest, DivergedRunViolatesThePositionClaimEvenWithSmallErrorsBefore) {
  SimulationResult r = run_with_xy_error(0.001);
  r.diverged = true;
  r.diverged_at_s = 12.0;
  r.diverged_reason = "tilt too large";
  const Claim c = position_error_claim(r);
  EXPECT_EQ(c.verdict, Verdict::kViolated);
  EXPECT_NE(c.detail.find("tilt too large"), std::string::npos);
}

TEST(ClaimsTest, DivergedShortRunIsViolatedNotUnjudged) {
  SimulationResult r = run_with_xy_error(kNaN);
  r.simulated_s = 1.0;
  r.diverged = true;
  r.diverged_at_s = 1.0;
  EXPECT_EQ(position_error_claim(r).verdict, Verdict::kViolated);
}

TEST(ClaimsTest, FullyActuatedHoldsBelowNinetyDegreesWithPositiveVerticalCommand) {
  SimulationResult r = run_with_xy_error(0.01);
  r.metrics.max_target_tilt_deg = 89.9;
  const Claim c = fully_actuated_claim(r);
  EXPECT_EQ(c.id, "sim.fully-actuated");
  EXPECT_EQ(c.verdict, Verdict::kHolds);
  EXPECT_DOUBLE_EQ(c.value, 89.9);
  EXPECT_DOUBLE_EQ(c.threshold, 90.0);
}

TEST(ClaimsTest, FullyActuatedViolatedAtNinetyDegrees) {
  SimulationResult r = run_with_xy_error(0.01);
  r.metrics.max_target_tilt_deg = 90.0;
  EXPECT_EQ(fully_actuated_claim(r).verdict, Verdict::kViolated);
}

TEST(ClaimsTest, FullyActuatedViolatedWhenTau3PlusGIsNotPositive) {
  // τ3 + g = 0 is exactly the case where (11)-(12) lose the thrust direction.
  SimulationResult r = run_with_xy_error(0.01);
  r.metrics.min_vertical_accel_command_m_s2 = 0.0;
  EXPECT_EQ(fully_actuated_claim(r).verdict, Verdict::kViolated);
}

TEST(ClaimsTest, FullyActuatedNotJudgedWithoutSamples) {
  SimulationResult r;
  EXPECT_EQ(fully_actuated_claim(r).verdict, Verdict::kNotJudged);
}

TEST(ClaimsTest, SingleRunClaimsListsBothClaimsInOrder) {
  const auto claims = single_run_claims(run_with_xy_error(0.01));
  ASSERT_EQ(claims.size(), 2u);
  EXPECT_EQ(claims[0].id, "sim.position-error-after-3s");
  EXPECT_EQ(claims[1].id, "sim.fully-actuated");
}

TEST(ClaimsTest, CompareHoldsWhenAdrcIsLowerOnBothMetrics) {
  const Claim c = compare_claim(run_with_xy_error(0.01), run_with_xy_error(0.04));
  EXPECT_EQ(c.id, "compare.adrc-position-error-below-pid");
  EXPECT_EQ(c.verdict, Verdict::kHolds);
  EXPECT_DOUBLE_EQ(c.value, 0.25);  // 0.01 / 0.04
}

TEST(ClaimsTest, CompareViolatedWhenAdrcIsNotLowerOnOneMetric) {
  SimulationResult adrc = run_with_xy_error(0.01);
  SimulationResult pid = run_with_xy_error(0.04);
  adrc.metrics.rms_position_error_after_10s_m = pid.metrics.rms_position_error_after_10s_m;
  EXPECT_EQ(compare_claim(adrc, pid).verdict, Verdict::kViolated);  // equal is not "less"
}

TEST(ClaimsTest, CompareNotJudgedWhenRunsAreTooShortForTheRms) {
  SimulationResult adrc = run_with_xy_error(0.01);
  SimulationResult pid = run_with_xy_error(0.04);
  adrc.metrics.rms_position_error_after_10s_m = kNaN;
  pid.metrics.rms_position_error_after_10s_m = kNaN;
  EXPECT_EQ(compare_claim(adrc, pid).verdict, Verdict::kNotJudged);
}

TEST(ClaimsTest, CompareViolatedWhenAdrcDiverges) {
  SimulationResult adrc = run_with_xy_error(0.01);
  adrc.diverged = true;
  EXPECT_EQ(compare_claim(adrc, run_with_xy_error(0.04)).verdict, Verdict::kViolated);
}

TEST(ClaimsTest, CompareHoldsWhenOnlyPidDiverges) {
  SimulationResult pid = run_with_xy_error(0.001);
  pid.diverged = true;
  EXPECT_EQ(compare_claim(run_with_xy_error(0.01), pid).verdict, Verdict::kHolds);
}

}  // namespace
}  // namespace qc
