// SPDX-License-Identifier: MIT
#include "certify/region.h"

#include <gtest/gtest.h>

#include "certify/conditions.h"
#include "core/error.h"

namespace qc {
namespace {

constexpr double kBeta1Lo = 100.0, kBeta1Hi = 3000.0;
constexpr double kBeta2Lo = 0.0, kBeta2Hi = 1.0e7;

RegionOptions eso_condition_plane() {
  RegionOptions o;
  o.parameters = {{"attitude.roll.beta1", "1/s", kBeta1Lo, kBeta1Hi},
                  {"attitude.roll.beta2", "rad^0.5/s^2.5", kBeta2Lo, kBeta2Hi}};
  o.max_depth = 16;
  o.min_relative_width = 1.0 / 64.0;
  o.reference_point = {1.4e3, 2.9e4};
  return o;
}

TEST(RegionTest, CertifiedBoxesLieAboveTheParabolaAndFalsifiedOnesBelow) {
  const auto c = make_condition("eso-condition", {});
  const RegionResult r = certify_region(*c, eso_condition_plane());
  ASSERT_FALSE(r.leaves.empty());
  for (const auto& leaf : r.leaves) {
    const Interval b1 = leaf.box[0], b2 = leaf.box[1];
    if (leaf.decision.verdict == Verdict::kCertified) {
      // Every point of the box: β2 >= b2.lo > ¾·b1.hi² >= ¾·β1².
      EXPECT_GT(b2.lo(), 0.75 * b1.hi() * b1.hi());
    } else if (leaf.decision.verdict == Verdict::kFalsified) {
      EXPECT_LE(b2.hi(), 0.75 * b1.lo() * b1.lo());
      ASSERT_TRUE(leaf.witness.has_value());
      EXPECT_LE((*leaf.witness)[1], 0.75 * (*leaf.witness)[0] * (*leaf.witness)[0]);
    }
  }
}

TEST(RegionTest, VolumeFractionsBracketTheExactAreaAboveTheParabola) {
  const auto c = make_condition("eso-condition", {});
  const RegionResult r = certify_region(*c, eso_condition_plane());
  // Area of {β2 > ¾β1²} in the box: ∫ (β2hi - ¾β1²) dβ1 (¾β1² < β2hi on the whole β1 range).
  const double area = kBeta2Hi * (kBeta1Hi - kBeta1Lo) -
                      0.25 * (kBeta1Hi * kBeta1Hi * kBeta1Hi - kBeta1Lo * kBeta1Lo * kBeta1Lo);
  const double exact = area / ((kBeta1Hi - kBeta1Lo) * (kBeta2Hi - kBeta2Lo));
  EXPECT_NEAR(r.certified_fraction + r.falsified_fraction + r.undecided_fraction, 1.0, 1e-12);
  EXPECT_LE(r.certified_fraction, exact);
  EXPECT_GE(r.certified_fraction + r.undecided_fraction, exact);
  EXPECT_LT(r.undecided_fraction, 0.1);  // only boundary cells of 1/64 x 1/64 remain
}

TEST(RegionTest, ThePapersRollGainsViolateTheQuotedCondition) {
  // Table 2 roll: β1 = 1400, β2 = 29000 < ¾·1400² = 1.47e6.
  const auto c = make_condition("eso-condition", {});
  const RegionResult r = certify_region(*c, eso_condition_plane());
  ASSERT_TRUE(r.reference.has_value());
  EXPECT_EQ(r.reference->verdict, Verdict::kFalsified);
  EXPECT_DOUBLE_EQ(r.reference->margins[0], 2.9e4 - 0.75 * 1.4e3 * 1.4e3);
}

TEST(RegionTest, LeavesDoNotDependOnTheThreadCount) {
  const auto c = make_condition("eso-condition", {});
  RegionOptions o = eso_condition_plane();
  o.threads = 1;
  const RegionResult a = certify_region(*c, o);
  o.threads = 3;
  const RegionResult b = certify_region(*c, o);
  ASSERT_EQ(a.leaves.size(), b.leaves.size());
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    EXPECT_EQ(a.leaves[i].decision.verdict, b.leaves[i].decision.verdict);
    EXPECT_EQ(a.leaves[i].box[0].lo(), b.leaves[i].box[0].lo());
    EXPECT_EQ(a.leaves[i].box[1].hi(), b.leaves[i].box[1].hi());
  }
  EXPECT_EQ(a.certified_fraction, b.certified_fraction);
}

TEST(RegionTest, SplitsStopAtTheResolution) {
  const auto c = make_condition("eso-condition", {});
  RegionOptions o = eso_condition_plane();
  o.min_relative_width = 0.25;
  const RegionResult r = certify_region(*c, o);
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict != Verdict::kUndecided) continue;
    EXPECT_LE(leaf.box[0].width() / (kBeta1Hi - kBeta1Lo), 0.25);
    EXPECT_LE(leaf.box[1].width() / (kBeta2Hi - kBeta2Lo), 0.25);
  }
}

TEST(RegionTest, RejectsBadRangesDepthsAndParametersTheConditionDoesNotRead) {
  const auto c = make_condition("eso-condition", {});
  RegionOptions inverted = eso_condition_plane();
  inverted.parameters[0].lo = 5000.0;
  EXPECT_THROW(certify_region(*c, inverted), InvalidInput);
  RegionOptions empty = eso_condition_plane();
  empty.parameters[1].hi = empty.parameters[1].lo;
  EXPECT_THROW(certify_region(*c, empty), InvalidInput);
  RegionOptions depth = eso_condition_plane();
  depth.max_depth = 0;
  EXPECT_THROW(certify_region(*c, depth), InvalidInput);
  RegionOptions foreign = eso_condition_plane();
  foreign.parameters.push_back({"position.x.k", "1/m", 1.0, 2.0});
  EXPECT_THROW(certify_region(*c, foreign), InvalidInput);
  RegionOptions missing = eso_condition_plane();
  missing.parameters.pop_back();  // β2 neither ranged nor fixed
  EXPECT_THROW(certify_region(*c, missing), InvalidInput);
}

}  // namespace
}  // namespace qc
