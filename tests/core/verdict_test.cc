// SPDX-License-Identifier: MIT
#include "quadcert/core/verdict.h"

#include <gtest/gtest.h>

#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(VerdictTest, EveryWordParsesBackToItsVerdict) {
  for (Verdict v : {Verdict::kHolds, Verdict::kViolated, Verdict::kHoldsApproximately,
                    Verdict::kVacuous, Verdict::kNotJudged, Verdict::kCertified,
                    Verdict::kFalsified, Verdict::kUndecided, Verdict::kHoldsOnSamples}) {
    EXPECT_EQ(parse_verdict(to_string(v)), v);
  }
  EXPECT_THROW(parse_verdict("proved"), InvalidInput);
}

TEST(VerdictTest, VacuousNotJudgedAndUndecidedShowNothing) {
  EXPECT_TRUE(verdict_shows_claim(Verdict::kHolds));
  EXPECT_TRUE(verdict_shows_claim(Verdict::kHoldsApproximately));
  EXPECT_TRUE(verdict_shows_claim(Verdict::kCertified));
  EXPECT_TRUE(verdict_shows_claim(Verdict::kHoldsOnSamples));
  EXPECT_EQ(std::string(to_string(Verdict::kHoldsOnSamples)), "holds-on-samples");
  for (Verdict v : {Verdict::kVacuous, Verdict::kNotJudged, Verdict::kUndecided}) {
    EXPECT_FALSE(verdict_shows_claim(v));
    EXPECT_FALSE(verdict_refutes_claim(v));
  }
  EXPECT_TRUE(verdict_refutes_claim(Verdict::kViolated));
  EXPECT_TRUE(verdict_refutes_claim(Verdict::kFalsified));
}

}  // namespace
}  // namespace qc
