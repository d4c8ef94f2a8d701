// SPDX-License-Identifier: MIT
#include "quadcert/report/verdict_json.h"

#include <gtest/gtest.h>

#include <limits>

namespace qc {
namespace {

TEST(VerdictJsonTest, AJudgementWritesItsVerdictValueThresholdAndMargin) {
  const Judgement j = judge_at_most(5.0, 8.0, "the saturation bound", Verdict::kHoldsApproximately);
  Json e;
  add_judgement(e, j, "worst");
  EXPECT_EQ(e["verdict"], "holds-approximately");
  EXPECT_EQ(e["shown"], true);
  EXPECT_DOUBLE_EQ(e["value"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(e["threshold"].get<double>(), 8.0);
  EXPECT_EQ(e["threshold_name"], "the saturation bound");
  EXPECT_DOUBLE_EQ(e["margin"].get<double>(), 3.0);
  EXPECT_FALSE(e.contains("reason"));
  EXPECT_FALSE(e.contains("worst"));
}

TEST(VerdictJsonTest, NonFiniteValuesAreNullAndTheReasonIsWritten) {
  const Judgement j = judge_at_most(std::numeric_limits<double>::infinity(), 1.0, "t");
  Json e;
  add_judgement(e, j, "counterexample");
  EXPECT_EQ(e["verdict"], "not-judged");
  EXPECT_EQ(e["shown"], false);
  EXPECT_TRUE(e["value"].is_null());
  EXPECT_EQ(e["reason"], kNonFiniteEvaluation);
}

TEST(VerdictJsonTest, TheCounterexampleGoesUnderTheGivenKeyWithItsReplay) {
  Judgement j = judge_at_most(2.0, 1.0, "t");
  Counterexample c;
  c.trajectory = 7;
  c.t_s = 0.5;
  c.state = {{"x_tilde1_m", 0.25}, {"x_tilde2_m_s", std::numeric_limits<double>::quiet_NaN()}};
  c.value = 2.0;
  c.replay = "quadcert lyapunov-check --replay 7";
  j.counterexample = c;
  Json e;
  add_judgement(e, j, "counterexample");
  const Json& x = e["counterexample"];
  EXPECT_EQ(x["trajectory"], 7);
  EXPECT_DOUBLE_EQ(x["time_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(x["state"]["x_tilde1_m"].get<double>(), 0.25);
  EXPECT_TRUE(x["state"]["x_tilde2_m_s"].is_null());
  EXPECT_EQ(x["replay"], "quadcert lyapunov-check --replay 7");
  Counterexample gains;  // a claim about gains has no trajectory
  EXPECT_TRUE(counterexample_to_json(gains)["trajectory"].is_null());
}

TEST(VerdictJsonTest, CountsNameEveryVerdictAndTheNotShownTotal) {
  VerdictCounts c;
  c.add(Verdict::kHolds);
  c.add(Verdict::kVacuous);
  c.add(Verdict::kNotJudged);
  const Json j = verdict_counts_to_json(c);
  EXPECT_EQ(j["holds"], 1);
  EXPECT_EQ(j["vacuous"], 1);
  EXPECT_EQ(j["not_judged"], 1);
  EXPECT_EQ(j["violated"], 0);
  EXPECT_EQ(j["not_shown"], 2);
  EXPECT_EQ(j["total"], 3);
  EXPECT_FALSE(j.contains("certified"));
}

}  // namespace
}  // namespace qc
