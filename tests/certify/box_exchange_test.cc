// SPDX-License-Identifier: MIT
#include "quadcert/certify/box_exchange.h"

#include <gtest/gtest.h>

#include <barrier>
#include <stdexcept>
#include <thread>

#include "../support/region_test_util.h"
#include "quadcert/certify/conditions.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

using namespace region_test;  // NOLINT: the shared plane and comparison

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
