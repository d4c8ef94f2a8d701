// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The exact binary encoding (core/bytes.h: little-endian, doubles bit for bit) of the state
/// of a gain-region run: the records of a box and of a box's decision, the state of the branch
/// and bound of one condition (certify/region.h) and that of a whole run, one state per
/// condition started (certify/gain_region.h). The checkpoint file
/// (report/gain_region_checkpoint.h) holds a run's state; the MPI exchange
/// (certify/box_exchange.h) sends box and decision records.
///
/// Run state, format version 1: the magic "qcgrv1" (8 bytes), the number of states, then each
/// state: dimensions, boxes decided, seconds, the leaves (box record + decision record each),
/// the boxes of the current level not yet decided, the boxes of the next level (box records).
/// Box record: (lo, hi) per dimension, depth (int32). Decision record: verdict (uint8), the
/// number of margins, (lo, hi) per margin, worst_margin_lo. What follows from the boxes
/// (relative volumes, falsified witnesses) is recomputed on decoding, not stored.

#include <cstddef>
#include <string>
#include <vector>

#include "quadcert/certify/gain_region.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/bytes.h"

namespace qc {

/// A box record.
void encode_box(const std::vector<Interval>& box, int depth, ByteWriter& out);
/// Reads a box record of `dims` dimensions; fails `in` (InvalidInput) on lo > hi or a negative
/// depth.
RegionBox decode_box(ByteReader& in, std::size_t dims);
/// Bytes of one box record with `dims` dimensions (the smallest size of a counted item).
std::size_t encoded_box_bytes(std::size_t dims);

/// A decision record.
void encode_decision(const BoxDecision& decision, ByteWriter& out);
/// Reads a decision record; fails `in` on a verdict other than certified, falsified or
/// undecided, or a margin with lo > hi.
BoxDecision decode_decision(ByteReader& in);

/// The state of one condition's branch and bound. decode_region_state recomputes what follows
/// from the boxes (volumes, falsified witnesses) for `options` and throws InvalidInput naming
/// the reader's `what` when the bytes are damaged or do not fit the options.
void encode_region_state(const RegionState& state, ByteWriter& out);
RegionState decode_region_state(ByteReader& in, const RegionOptions& options);

/// The state of a run (one state per condition started, in options order; all but the last
/// finished). decode throws InvalidInput naming `what` when the bytes are damaged or do not
/// fit `options` (more conditions than configured, other dimensions, an unfinished state
/// before the last).
std::string encode_gain_region_state(const std::vector<const RegionState*>& states);
GainRegionState decode_gain_region_state(const std::string& bytes, const std::string& what,
                                         const GainRegionOptions& options);

}  // namespace qc
