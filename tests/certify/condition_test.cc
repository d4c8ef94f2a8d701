// SPDX-License-Identifier: MIT
#include "quadcert/certify/condition.h"

#include <gtest/gtest.h>

#include <limits>

#include "quadcert/core/error.h"

namespace qc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ConditionTest, MarginsDecideByTheirStrictness) {
  const std::vector<MarginSpec> strict = {{"a", "", true}};
  const std::vector<MarginSpec> loose = {{"a", "", false}};
  EXPECT_EQ(decide_from_margins({Interval(0.0, 1.0)}, strict).verdict, Verdict::kUndecided);
  EXPECT_EQ(decide_from_margins({Interval(0.0, 1.0)}, loose).verdict, Verdict::kCertified);
  EXPECT_EQ(decide_from_margins({Interval(-1.0, 0.0)}, strict).verdict, Verdict::kFalsified);
  EXPECT_EQ(decide_from_margins({Interval(-1.0, 0.0)}, loose).verdict, Verdict::kUndecided);
  const BoxDecision d = decide_from_margins({Interval(0.5, 1.0), Interval(0.25, kInf)},
                                            {{"a", "", true}, {"b", "", true}});
  EXPECT_EQ(d.verdict, Verdict::kCertified);
  EXPECT_EQ(d.worst_margin_lo, 0.25);
  // One failing margin falsifies the box even when another is undecided.
  EXPECT_EQ(decide_from_margins({Interval(-kInf, kInf), Interval(-2.0, -1.0)},
                                {{"a", "", true}, {"b", "", true}})
                .verdict,
            Verdict::kFalsified);
  EXPECT_THROW(decide_from_margins({Interval(1.0)}, {}), NumericalFailure);
}

TEST(ConditionTest, AFixedInputMustBeAPointAndTheMessageNamesItsKey) {
  EXPECT_EQ(fixed_input_value(Interval(0.5), "c", "k"), 0.5);
  EXPECT_EQ(fixed_input_value(0.25, "c", "k"), 0.25);
  try {
    (void)fixed_input_value(Interval(0.5, 0.6), "theorem2-23", "attitude.roll.sigma1");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()),
              "theorem2-23: attitude.roll.sigma1 must be a fixed value, not a range");
  }
}

}  // namespace
}  // namespace qc
