// SPDX-License-Identifier: MIT
#include "quadcert/core/judgement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace qc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(JudgementTest, AtMostHoldsWithItsMarginAndIsViolatedAbove) {
  const Judgement in = judge_at_most(0.5, 2.0, "two");
  EXPECT_EQ(in.verdict, Verdict::kHolds);
  EXPECT_DOUBLE_EQ(in.margin, 1.5);
  EXPECT_EQ(in.threshold_name, "two");
  EXPECT_EQ(judge_at_most(2.0, 2.0, "two").verdict, Verdict::kHolds);  // the bound is allowed
  const Judgement out = judge_at_most(9.77, 8.64, "saturation bound");
  EXPECT_EQ(out.verdict, Verdict::kViolated);
  EXPECT_TRUE(std::isnan(out.margin));
  EXPECT_DOUBLE_EQ(out.value, 9.77);
  EXPECT_DOUBLE_EQ(out.threshold, 8.64);
}

TEST(JudgementTest, AnApproximationWithinItsThresholdHoldsApproximately) {
  const Judgement j = judge_at_most(5.0, 8.0, "bound", Verdict::kHoldsApproximately);
  EXPECT_EQ(j.verdict, Verdict::kHoldsApproximately);
  EXPECT_DOUBLE_EQ(j.margin, 3.0);
  EXPECT_EQ(judge_at_most(9.0, 8.0, "bound", Verdict::kHoldsApproximately).verdict,
            Verdict::kViolated);
}

TEST(JudgementTest, NonFiniteValuesAreNeverAVerdictOnTheClaim) {
  for (double v : {kInf, -kInf, kNan}) {
    for (const Judgement& j :
         {judge_at_most(v, 1.0, "t"), judge_below(v, 1.0, "t"), judge_above(v, 1.0, "t")}) {
      EXPECT_EQ(j.verdict, Verdict::kNotJudged);
      EXPECT_EQ(j.reason, kNonFiniteEvaluation);
    }
  }
  EXPECT_EQ(judge_at_most(1.0, kNan, "t").verdict, Verdict::kNotJudged);
}

TEST(JudgementTest, StrictComparisonsRejectEquality) {
  EXPECT_EQ(judge_below(1.0, 1.0, "t").verdict, Verdict::kViolated);
  EXPECT_EQ(judge_below(0.5, 1.0, "t").verdict, Verdict::kHolds);
  EXPECT_EQ(judge_above(1.0, 1.0, "t").verdict, Verdict::kViolated);
  const Judgement j = judge_above(3.0, 1.0, "t");
  EXPECT_EQ(j.verdict, Verdict::kHolds);
  EXPECT_DOUBLE_EQ(j.margin, 2.0);
}

TEST(JudgementTest, VacuousAndNotJudgedCarryTheirReason) {
  const Judgement v = vacuous("no sample beyond zeta0*");
  EXPECT_EQ(v.verdict, Verdict::kVacuous);
  EXPECT_EQ(v.reason, "no sample beyond zeta0*");
  EXPECT_EQ(not_judged("no a-priori bound").verdict, Verdict::kNotJudged);
}

TEST(JudgementTest, CountsTreatVacuousAndNotJudgedAsNotShown) {
  VerdictCounts c;
  EXPECT_FALSE(c.all_shown());  // nothing shown by no entries
  c.add(Verdict::kHolds);
  c.add(Verdict::kHoldsApproximately);
  EXPECT_TRUE(c.all_shown());
  c.add(Verdict::kVacuous);
  EXPECT_FALSE(c.all_shown());
  EXPECT_EQ(c.not_shown(), 1);
  EXPECT_EQ(c.refuted(), 0);
  c.add(Verdict::kNotJudged);
  c.add(Verdict::kViolated);
  EXPECT_EQ(c.total(), 5);
  EXPECT_EQ(c.not_shown(), 2);
  EXPECT_EQ(c.refuted(), 1);
  EXPECT_EQ(c.text(), "holds 1, holds-approximately 1, violated 1, vacuous 1, not-judged 1");
}

}  // namespace
}  // namespace qc
