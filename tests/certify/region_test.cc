// SPDX-License-Identifier: MIT
#include "certify/region.h"

#include <gtest/gtest.h>

#include <barrier>
#include <csignal>
#include <limits>
#include <thread>

#include "certify/conditions.h"
#include "core/error.h"
#include "core/interrupt.h"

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

TEST(RegionTest, EncodedStatesRoundTripExactlyIncludingInfiniteMargins) {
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

/// An in-process stand-in for MPI: `size` threads, each a "rank", meeting at a barrier.
class ThreadExchange final : public BoxExchange {
 public:
  struct Shared {
    explicit Shared(int n) : size(n), slots(std::size_t(n)), barrier(n) {}
    int size;
    std::vector<std::string> slots;
    std::barrier<> barrier;
  };
  ThreadExchange(Shared& shared, int rank) : shared_(shared), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return shared_.size; }
  std::vector<std::string> all_gather(const std::string& mine) const override {
    shared_.slots[std::size_t(rank_)] = mine;
    shared_.barrier.arrive_and_wait();
    std::vector<std::string> all = shared_.slots;
    shared_.barrier.arrive_and_wait();  // nobody overwrites a slot before all have read it
    return all;
  }

 private:
  Shared& shared_;
  int rank_;
};

TEST(RegionTest, SeveralProcessesGiveTheLeavesOfOne) {
  const auto c = make_condition("eso-condition", {});
  RegionOptions o = fine_eso_condition_plane();
  o.threads = 1;
  const RegionResult one = certify_region(*c, o);
  for (const int size : {2, 3}) {
    ThreadExchange::Shared shared(size);
    std::vector<RegionResult> results(static_cast<std::size_t>(size));
    std::vector<std::thread> ranks;
    for (int r = 0; r < size; ++r) {
      ranks.emplace_back([&, r] {
        const ThreadExchange exchange(shared, r);
        RegionRunControl control;
        control.exchange = &exchange;
        control.chunk_boxes = kTestChunkBoxes;
        results[std::size_t(r)] = certify_region(*c, o, control);
      });
    }
    for (auto& t : ranks) t.join();
    for (const auto& r : results) expect_same_leaves(one, r);
  }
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
