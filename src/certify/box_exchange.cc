// SPDX-License-Identifier: MIT
#include "quadcert/certify/box_exchange.h"

#include <cstdint>
#include <exception>

#include "quadcert/certify/checkpoint_codec.h"
#include "quadcert/core/bytes.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"

namespace qc {

namespace {

/// What each process sends first after deciding its slice of a chunk.
enum class SliceStatus : std::uint8_t { kOk = 0, kFailed = 1 };

}  // namespace

ChunkSlice chunk_slice(std::size_t count, int rank, int size) {
  const auto begin = [&](int r) { return count * std::size_t(r) / std::size_t(size); };
  return {begin(rank), begin(rank + 1)};
}

bool exchange_decided_slices(const BoxExchange& exchange, const RegionOptions& o, std::size_t count,
                             std::vector<SlotLeaves>& decided,
                             const std::function<void(ChunkSlice)>& decide_slice) {
  const int size = exchange.size();
  const int rank = exchange.rank();
  const ChunkSlice own = chunk_slice(count, rank, size);
  ByteWriter mine;
  try {
    decide_slice(own);
    mine.put<std::uint8_t>(std::uint8_t(SliceStatus::kOk));
    mine.put<std::uint8_t>(interrupt_requested() ? 1 : 0);
    for (std::size_t k = own.begin; k < own.end; ++k) {
      mine.put<std::uint64_t>(decided[k].size());
      for (const RegionLeaf& leaf : decided[k]) {
        encode_box(leaf.box, leaf.depth, mine);
        encode_decision(leaf.decision, mine);
      }
    }
  } catch (const std::exception& e) {
    ByteWriter failed;
    failed.put<std::uint8_t>(std::uint8_t(SliceStatus::kFailed));
    failed.put<std::uint8_t>(interrupt_requested() ? 1 : 0);
    failed.put_string(e.what());
    mine = std::move(failed);
  }
  const std::vector<std::string> all = exchange.all_gather(mine.bytes());
  bool stop = false;
  const std::size_t dims = o.parameters.size();
  for (int r = 0; r < size; ++r) {
    ByteReader in(all[std::size_t(r)], "the decisions of MPI rank " + std::to_string(r));
    const auto status = SliceStatus(in.get<std::uint8_t>());
    stop = stop || in.get<std::uint8_t>() != 0;
    if (status != SliceStatus::kOk) {
      throw NumericalFailure("MPI rank " + std::to_string(r) + ": " + in.get_string());
    }
    if (r == rank) continue;
    const ChunkSlice theirs = chunk_slice(count, r, size);
    for (std::size_t k = theirs.begin; k < theirs.end; ++k) {
      const std::size_t pieces = in.get_count(encoded_box_bytes(dims));
      decided[k].resize(pieces);
      for (RegionLeaf& leaf : decided[k]) {
        const RegionBox b = decode_box(in, dims);
        leaf.box = b.box;
        leaf.depth = b.depth;
        leaf.decision = decode_decision(in);
        leaf.relative_volume = relative_volume(leaf.box, o);
        if (leaf.decision.verdict == Verdict::kFalsified) leaf.witness = box_midpoint(leaf.box);
      }
    }
  }
  return stop;
}

}  // namespace qc
