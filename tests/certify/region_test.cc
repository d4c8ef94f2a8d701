// SPDX-License-Identifier: MIT
#include "quadcert/certify/region.h"

#include <gtest/gtest.h>

#include <csignal>
#include <limits>
#include <stdexcept>

#include "../support/region_test_util.h"
#include "quadcert/certify/checkpoint_codec.h"
#include "quadcert/certify/conditions.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"

namespace qc {
namespace {

using namespace region_test;  // NOLINT: the shared plane and comparison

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

TEST(RegionTest, ResumingFromTheStateAfterAnyChunkGivesTheLeavesOfAnUninterruptedRun) {
  const auto c = make_condition("eso-condition", {});
  const RegionOptions o = fine_eso_condition_plane();
  std::vector<std::string> states;  // encoded after every chunk
  bool mid_level = false;           // some chunk ended inside a level
  RegionRunControl record;
  record.chunk_boxes = kTestChunkBoxes;
  record.after_chunk = [&](const RegionState& s, bool stopping) {
    EXPECT_FALSE(stopping);
    ByteWriter w;
    encode_region_state(s, w);
    states.push_back(w.take());
    mid_level = mid_level || (s.level_done > 0 && s.level_done < s.level.size());
  };
  const RegionResult whole = certify_region(*c, o, record);
  ASSERT_GT(states.size(), 10u);
  ASSERT_TRUE(mid_level) << "the plane is too coarse to test a resume inside a level";
  for (const std::size_t at : {std::size_t(0), states.size() / 3, states.size() - 2}) {
    ByteReader in(states[at], "state");
    const RegionState s = decode_region_state(in, o);
    EXPECT_TRUE(in.at_end());
    RegionRunControl resume;
    resume.resume = &s;
    resume.chunk_boxes = kTestChunkBoxes;
    long chunks_after = 0;
    resume.after_chunk = [&](const RegionState&, bool) { ++chunks_after; };
    const RegionResult resumed = certify_region(*c, o, resume);
    expect_same_leaves(whole, resumed);
    EXPECT_EQ(chunks_after, long(states.size() - 1 - at)) << "no chunk is decided twice";
  }
}

TEST(RegionTest, ASimulatedConditionIsNotBranchedAndBounded) {
  PerformanceSettings p;
  p.keys = {"attitude.roll.beta1", "attitude.roll.beta2"};
  const auto c = make_performance_condition(p);
  EXPECT_THROW(certify_region(*c, eso_condition_plane()), std::logic_error);
}

TEST(RegionTest, ASignalStopsAtAChunkBoundaryAfterShowingTheState) {
  const auto c = make_condition("eso-condition", {});
  set_interrupt_for_testing(SIGTERM);
  int calls = 0;
  bool stopping_seen = false;
  RegionRunControl control;
  control.after_chunk = [&](const RegionState& s, bool stopping) {
    ++calls;
    stopping_seen = stopping;
    EXPECT_EQ(s.boxes_evaluated, 1);  // the first chunk: the initial box
  };
  EXPECT_THROW(certify_region(*c, fine_eso_condition_plane(), control), Interrupted);
  set_interrupt_for_testing(0);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(stopping_seen);
}

}  // namespace
}  // namespace qc
