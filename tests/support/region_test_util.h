// SPDX-License-Identifier: MIT
#pragma once
// What the branch-and-bound tests share (tests/certify/region_test.cc, box_exchange_test.cc):
// the (β1, β2) plane of eso-condition, whose exact split is the parabola β2 = ¾β1², and a
// comparison of two results leaf by leaf.
#include <gtest/gtest.h>

#include <cstddef>

#include "quadcert/certify/region.h"

namespace qc::region_test {

constexpr double kBeta1Lo = 100.0, kBeta1Hi = 3000.0;
constexpr double kBeta2Lo = 0.0, kBeta2Hi = 1.0e7;

/// The (β1, β2) plane of eso-condition for the roll axis, with the paper's point as reference.
RegionOptions eso_condition_plane() {
  RegionOptions o;
  o.parameters = {{"attitude.roll.beta1", "1/s", kBeta1Lo, kBeta1Hi},
                  {"attitude.roll.beta2", "rad^0.5/s^2.5", kBeta2Lo, kBeta2Hi}};
  o.max_depth = 16;
  o.min_relative_width = 1.0 / 64.0;
  o.reference_point = {1.4e3, 2.9e4};
  return o;
}

/// The plane at a resolution where deep levels hold more than one chunk of kTestChunkBoxes.
RegionOptions fine_eso_condition_plane() {
  RegionOptions o = eso_condition_plane();
  o.max_depth = 20;
  o.min_relative_width = 1.0 / 256.0;
  o.threads = 2;
  return o;
}
/// Chunks small enough to end inside the levels of fine_eso_condition_plane().
constexpr std::size_t kTestChunkBoxes = 64;

/// Leaves equal in every number a report writes (boxes, depth, verdict, margins, witness).
void expect_same_leaves(const RegionResult& a, const RegionResult& b) {
  ASSERT_EQ(a.leaves.size(), b.leaves.size());
  EXPECT_EQ(a.boxes_evaluated, b.boxes_evaluated);
  EXPECT_EQ(a.certified_fraction, b.certified_fraction);
  EXPECT_EQ(a.undecided_fraction, b.undecided_fraction);
  EXPECT_EQ(a.counterexamples_in_undecided, b.counterexamples_in_undecided);
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    const RegionLeaf &x = a.leaves[i], &y = b.leaves[i];
    ASSERT_EQ(x.box.size(), y.box.size());
    for (std::size_t j = 0; j < x.box.size(); ++j) {
      ASSERT_EQ(x.box[j].lo(), y.box[j].lo()) << i;
      ASSERT_EQ(x.box[j].hi(), y.box[j].hi()) << i;
    }
    ASSERT_EQ(x.depth, y.depth);
    ASSERT_EQ(x.decision.verdict, y.decision.verdict) << i;
    ASSERT_EQ(x.decision.margins.size(), y.decision.margins.size());
    for (std::size_t k = 0; k < x.decision.margins.size(); ++k) {
      ASSERT_EQ(x.decision.margins[k].lo(), y.decision.margins[k].lo());
      ASSERT_EQ(x.decision.margins[k].hi(), y.decision.margins[k].hi());
    }
    ASSERT_EQ(x.decision.worst_margin_lo, y.decision.worst_margin_lo);
    ASSERT_EQ(x.witness, y.witness) << i;
  }
}

}  // namespace qc::region_test
