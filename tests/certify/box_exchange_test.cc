// SPDX-License-Identifier: MIT
#include "certify/box_exchange.h"

#include <gtest/gtest.h>

#include <barrier>
#include <stdexcept>
#include <thread>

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

TEST(BoxExchangeTest, SeveralProcessesGiveTheLeavesOfOne) {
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

TEST(BoxExchangeTest, SlicesAreContiguousInRankOrderAndCoverTheChunk) {
  for (const std::size_t count :
       {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(64)}) {
    for (const int size : {1, 2, 3, 5}) {
      std::size_t next = 0;
      for (int r = 0; r < size; ++r) {
        const ChunkSlice s = chunk_slice(count, r, size);
        EXPECT_EQ(s.begin, next);
        EXPECT_LE(s.end - s.begin, count / std::size_t(size) + 1);
        next = s.end;
      }
      EXPECT_EQ(next, count);
    }
  }
}

TEST(BoxExchangeTest, AFailureOnOneRankStopsEveryRankWithItsMessage) {
  RegionOptions o = eso_condition_plane();
  ThreadExchange::Shared shared(2);
  std::vector<std::string> messages(2);
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r) {
    ranks.emplace_back([&, r] {
      const ThreadExchange exchange(shared, r);
      std::vector<SlotLeaves> decided(4);
      try {
        (void)exchange_decided_slices(exchange, o, 4, decided, [&](ChunkSlice) {
          if (r == 1) throw std::runtime_error("rank one could not decide");
        });
      } catch (const NumericalFailure& e) {
        messages[std::size_t(r)] = e.what();
      }
    });
  }
  for (auto& t : ranks) t.join();
  for (const auto& m : messages) {
    EXPECT_NE(m.find("MPI rank 1: rank one could not decide"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace qc
