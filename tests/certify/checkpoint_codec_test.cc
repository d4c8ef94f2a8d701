// SPDX-License-Identifier: MIT
#include "quadcert/certify/checkpoint_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(CheckpointCodecTest, EncodedStatesRoundTripExactlyIncludingInfiniteMargins) {
  RegionState s;
  RegionLeaf leaf;
  leaf.box = {Interval(0.1, 0.3), Interval(-2.0, 5.0)};
  leaf.depth = 3;
  leaf.decision.verdict = Verdict::kUndecided;
  leaf.decision.margins = {Interval(-std::numeric_limits<double>::infinity(), 0.7),
                           Interval(-0.0, 1e-300)};
  leaf.decision.worst_margin_lo = -std::numeric_limits<double>::infinity();
  s.leaves.push_back(leaf);
  s.level = {{leaf.box, 4}, {{Interval(0.3, 0.5), Interval(-2.0, 5.0)}, 4}};
  s.level_done = 1;
  s.boxes_evaluated = 17;
  s.seconds = 0.25;
  RegionOptions o;
  o.parameters = {{"a", "-", 0.0, 1.0}, {"b", "-", -2.0, 6.0}};
  ByteWriter w;
  encode_region_state(s, w);
  ByteReader in(w.bytes(), "state");
  const RegionState t = decode_region_state(in, o);
  ASSERT_EQ(t.leaves.size(), 1u);
  EXPECT_EQ(t.leaves[0].decision.margins[0].lo(), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::signbit(t.leaves[0].decision.margins[1].lo()));
  EXPECT_EQ(t.leaves[0].decision.margins[1].hi(), 1e-300);
  EXPECT_EQ(t.leaves[0].depth, 3);
  ASSERT_EQ(t.level.size(), 1u);  // only the boxes not yet decided
  EXPECT_EQ(t.level[0].box[0].lo(), 0.3);
  EXPECT_EQ(t.boxes_evaluated, 17);
  EXPECT_DOUBLE_EQ(t.undecided_volume, 0.2 * 7.0 / 8.0);  // relative widths 0.2 and 7/8
  // Truncated bytes or a state of another dimension are damaged.
  const std::string cut = w.bytes().substr(0, w.bytes().size() - 3);
  ByteReader short_in(cut, "state");
  EXPECT_THROW(decode_region_state(short_in, o), InvalidInput);
  RegionOptions three = o;
  three.parameters.push_back({"c", "-", 0.0, 1.0});
  ByteReader other_in(w.bytes(), "state");
  EXPECT_THROW(decode_region_state(other_in, three), InvalidInput);
}

TEST(CheckpointCodecTest, BoxAndDecisionRecordsHaveTheDocumentedSizes) {
  ByteWriter w;
  encode_box({Interval(1.0, 2.0), Interval(-3.0, 4.0)}, 7, w);
  EXPECT_EQ(w.bytes().size(), encoded_box_bytes(2));
  EXPECT_EQ(encoded_box_bytes(2), 2 * 2 * sizeof(double) + sizeof(std::int32_t));
  BoxDecision d;
  d.verdict = Verdict::kFalsified;
  d.margins = {Interval(-1.0, -0.5)};
  d.worst_margin_lo = -1.0;
  encode_decision(d, w);
  ByteReader in(w.bytes(), "records");
  const RegionBox b = decode_box(in, 2);
  EXPECT_EQ(b.depth, 7);
  EXPECT_EQ(b.box[1].lo(), -3.0);
  const BoxDecision e = decode_decision(in);
  EXPECT_EQ(e.verdict, Verdict::kFalsified);
  EXPECT_EQ(e.margins[0].hi(), -0.5);
  EXPECT_TRUE(in.at_end());
  // A verdict byte that is not certified, falsified or undecided is damage.
  std::string bad = w.bytes();
  bad[encoded_box_bytes(2)] = char(99);
  ByteReader bad_in(bad, "records");
  (void)decode_box(bad_in, 2);
  EXPECT_THROW(decode_decision(bad_in), InvalidInput);
}

TEST(CheckpointCodecTest, ARunStateStartsWithTheMagicAndRefusesMoreConditionsThanConfigured) {
  RegionState finished;  // an empty finished state (what a simulated condition leaves)
  const std::string bytes = encode_gain_region_state({&finished, &finished});
  EXPECT_EQ(bytes.substr(0, 6), "qcgrv1");
  GainRegionOptions o;
  o.conditions = {"eso-condition"};
  o.parameters = {{"attitude.roll.beta1", "", 1.0, 2.0}};
  EXPECT_THROW(decode_gain_region_state(bytes, "checkpoint", o), InvalidInput);
  o.conditions = {"eso-condition", "eso-condition"};
  const GainRegionState s = decode_gain_region_state(bytes, "checkpoint", o);
  ASSERT_EQ(s.conditions.size(), 2u);
  EXPECT_TRUE(s.conditions[1].finished());
}

}  // namespace
}  // namespace qc
