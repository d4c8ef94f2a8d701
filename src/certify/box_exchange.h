// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The exchange of a chunk's decisions between the processes of one gain-region run
/// (certify/region.h): each process decides a contiguous slice of the chunk, encodes its leaves
/// (certify/checkpoint_codec.h's box and decision records), and every process gathers every
/// slice in rank order, so that all hold the same leaves, in the order one process would have
/// produced. A process that fails sends its message instead of leaves, so that every process
/// stops with it at the same collective. The transport is a BoxExchange: MPI
/// (certify/mpi_exchange.h), or threads in the tests.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "quadcert/certify/region.h"

namespace qc {

/// The exchange of the decisions of a chunk between the processes of one run. Every process
/// of the run must call all_gather the same number of times (a collective).
class BoxExchange {
 public:
  virtual ~BoxExchange() = default;
  virtual int rank() const = 0;  ///< this process, 0 .. size() - 1
  virtual int size() const = 0;  ///< processes in the run, >= 1
  /// Every process passes its bytes; returns every process's bytes in rank order.
  virtual std::vector<std::string> all_gather(const std::string& mine) const = 0;
};

/// The leaves one box of a chunk became (one, or up to three for a monotone condition).
using SlotLeaves = std::vector<RegionLeaf>;

/// The boxes [begin, end) of a chunk that one process decides.
struct ChunkSlice {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The slice of process `rank` of `size` in a chunk of `count` boxes: contiguous, in rank
/// order, sizes differing by at most one, together the whole chunk.
ChunkSlice chunk_slice(std::size_t count, int rank, int size);

/// Decides this process's slice with `decide_slice` (which fills decided[begin .. end)), then
/// gathers every process's leaves into `decided` (count slots, one per box of the chunk; the
/// leaves of the other processes get their relative volumes for `options` and, when
/// falsified, their midpoints as witnesses). Returns whether any process has received a signal.
/// Throws NumericalFailure naming the rank and its message when a process failed to decide its
/// slice, and InvalidInput when a message is damaged.
bool exchange_decided_slices(const BoxExchange& exchange, const RegionOptions& options,
                             std::size_t count, std::vector<SlotLeaves>& decided,
                             const std::function<void(ChunkSlice)>& decide_slice);

}  // namespace qc
