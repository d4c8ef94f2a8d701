// SPDX-License-Identifier: MIT
#include "quadcert/certify/checkpoint_codec.h"

#include <algorithm>
#include <cstdint>

namespace qc {

namespace {

/// First bytes of an encoded run state (format version 1).
constexpr std::uint64_t kStateMagic = 0x3176'7267'6371ull;  // "qcgrv1" in little-endian ASCII

}  // namespace

void encode_decision(const BoxDecision& d, ByteWriter& out) {
  out.put<std::uint8_t>(std::uint8_t(d.verdict));
  out.put<std::uint64_t>(d.margins.size());
  for (const auto& m : d.margins) {
    out.put(m.lo());
    out.put(m.hi());
  }
  out.put(d.worst_margin_lo);
}

BoxDecision decode_decision(ByteReader& in) {
  BoxDecision d;
  const auto v = in.get<std::uint8_t>();
  if (v != std::uint8_t(Verdict::kCertified) && v != std::uint8_t(Verdict::kFalsified) &&
      v != std::uint8_t(Verdict::kUndecided)) {
    in.fail();
  }
  d.verdict = Verdict(v);
  const std::size_t n = in.get_count(2 * sizeof(double));
  d.margins.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double lo = in.get<double>();
    const double hi = in.get<double>();
    if (!(lo <= hi)) in.fail();
    d.margins.emplace_back(lo, hi);
  }
  d.worst_margin_lo = in.get<double>();
  return d;
}

void encode_box(const std::vector<Interval>& box, int depth, ByteWriter& out) {
  for (const auto& x : box) {
    out.put(x.lo());
    out.put(x.hi());
  }
  out.put<std::int32_t>(depth);
}

std::size_t encoded_box_bytes(std::size_t dims) {
  return dims * 2 * sizeof(double) + sizeof(std::int32_t);
}

RegionBox decode_box(ByteReader& in, std::size_t dims) {
  RegionBox b;
  b.box.reserve(dims);
  for (std::size_t j = 0; j < dims; ++j) {
    const double lo = in.get<double>();
    const double hi = in.get<double>();
    if (!(lo <= hi)) in.fail();
    b.box.emplace_back(lo, hi);
  }
  b.depth = in.get<std::int32_t>();
  if (b.depth < 0) in.fail();
  return b;
}

void encode_region_state(const RegionState& s, ByteWriter& out) {
  std::size_t dims = 0;  // every box of a state has the same dimension
  if (!s.leaves.empty()) {
    dims = s.leaves[0].box.size();
  } else if (!s.level.empty()) {
    dims = s.level[0].box.size();
  } else if (!s.next.empty()) {
    dims = s.next[0].box.size();
  }
  out.put<std::uint64_t>(dims);
  out.put<std::int64_t>(s.boxes_evaluated);
  out.put(s.seconds);
  out.put<std::uint64_t>(s.leaves.size());
  for (const auto& leaf : s.leaves) {
    encode_box(leaf.box, leaf.depth, out);
    encode_decision(leaf.decision, out);
  }
  out.put<std::uint64_t>(s.level.size() - std::min(s.level_done, s.level.size()));
  for (std::size_t i = s.level_done; i < s.level.size(); ++i) {
    encode_box(s.level[i].box, s.level[i].depth, out);
  }
  out.put<std::uint64_t>(s.next.size());
  for (const auto& n : s.next) encode_box(n.box, n.depth, out);
}

RegionState decode_region_state(ByteReader& in, const RegionOptions& o) {
  const std::size_t dims = o.parameters.size();
  const auto stored_dims = in.get<std::uint64_t>();
  RegionState s;
  s.boxes_evaluated = in.get<std::int64_t>();
  s.seconds = in.get<double>();
  const std::size_t box_bytes = encoded_box_bytes(dims);
  const std::size_t leaves = in.get_count(box_bytes);
  if (stored_dims != dims && stored_dims != 0) in.fail();
  s.leaves.reserve(leaves);
  for (std::size_t i = 0; i < leaves; ++i) {
    const RegionBox b = decode_box(in, dims);
    RegionLeaf leaf;
    leaf.box = b.box;
    leaf.depth = b.depth;
    leaf.decision = decode_decision(in);
    leaf.relative_volume = relative_volume(leaf.box, o);
    switch (leaf.decision.verdict) {
      case Verdict::kCertified:
        s.certified_volume += leaf.relative_volume;
        break;
      case Verdict::kFalsified:
        leaf.witness = box_midpoint(leaf.box);
        s.falsified_volume += leaf.relative_volume;
        break;
      default:
        s.undecided_volume += leaf.relative_volume;
        break;
    }
    s.leaves.push_back(std::move(leaf));
  }
  const std::size_t level = in.get_count(box_bytes);
  for (std::size_t i = 0; i < level; ++i) s.level.push_back(decode_box(in, dims));
  const std::size_t next = in.get_count(box_bytes);
  for (std::size_t i = 0; i < next; ++i) s.next.push_back(decode_box(in, dims));
  if (s.boxes_evaluated < 0) in.fail();
  return s;
}

std::string encode_gain_region_state(const std::vector<const RegionState*>& states) {
  ByteWriter out;
  out.put(kStateMagic);
  out.put<std::uint64_t>(states.size());
  for (const RegionState* s : states) encode_region_state(*s, out);
  return out.take();
}

GainRegionState decode_gain_region_state(const std::string& bytes, const std::string& what,
                                         const GainRegionOptions& options) {
  ByteReader in(bytes, what);
  if (in.get<std::uint64_t>() != kStateMagic) in.fail();
  const std::size_t n = in.get_count(1);
  if (n > options.conditions.size()) in.fail();
  GainRegionState state;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = make_condition(options.conditions[i], options.settings);
    state.conditions.push_back(decode_region_state(in, region_options_for(*c, options)));
  }
  if (!in.at_end()) in.fail();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!state.conditions[i].finished()) in.fail();  // only the last may be unfinished
  }
  return state;
}

}  // namespace qc
