// SPDX-License-Identifier: MIT
#include "certify/region.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/format.h"
#include "core/interrupt.h"
#include "core/parallel.h"

namespace qc {

void RegionOptions::validate() const {
  if (parameters.empty()) throw InvalidInput("gain-region: no parameter ranges given");
  std::set<std::string> seen;
  for (const auto& p : parameters) {
    if (!std::isfinite(p.lo) || !std::isfinite(p.hi)) {
      throw InvalidInput("parameter " + p.key + ": range [" + format_number(p.lo) + ", " +
                         format_number(p.hi) + "] must be finite");
    }
    if (!(p.lo < p.hi)) {
      throw InvalidInput("parameter " + p.key + ": range [" + format_number(p.lo) + ", " +
                         format_number(p.hi) + "] is empty or inverted (need min < max)");
    }
    if (!seen.insert(p.key).second) {
      throw InvalidInput("parameter " + p.key + ": given twice");
    }
  }
  require(max_depth >= 1, "max_depth", max_depth, ">= 1");
  require(min_relative_width > 0.0 && min_relative_width <= 1.0, "min_relative_width",
          min_relative_width, "in (0, 1] (1 / resolution)");
  if (!reference_point.empty() && reference_point.size() != parameters.size()) {
    throw InvalidInput("reference point: " + std::to_string(reference_point.size()) +
                       " values for " + std::to_string(parameters.size()) + " parameters");
  }
}

namespace {

/// Adds a leaf's relative volume to the total of its verdict (anything not certified or
/// falsified is undecided): the running totals of the progress line and the result's fractions.
void add_leaf_volume(const RegionLeaf& leaf, double& certified, double& falsified,
                     double& undecided) {
  switch (leaf.decision.verdict) {
    case Verdict::kCertified:
      certified += leaf.relative_volume;
      break;
    case Verdict::kFalsified:
      falsified += leaf.relative_volume;
      break;
    default:
      undecided += leaf.relative_volume;
      break;
  }
}

/// Where each input of the condition comes from: a box dimension (index >= 0) or a fixed value.
struct Binding {
  std::vector<int> dimension;  ///< per input: box dimension or -1
  std::vector<double> fixed;   ///< per input: the fixed value (when dimension < 0)
};

Binding bind(const Condition& c, const RegionOptions& o) {
  const auto inputs = c.inputs();
  Binding b;
  std::vector<bool> used(o.parameters.size(), false);
  for (const auto& in : inputs) {
    int dim = -1;
    for (std::size_t j = 0; j < o.parameters.size(); ++j) {
      if (o.parameters[j].key == in.key) dim = int(j);
    }
    double value = 0.0;
    if (dim >= 0) {
      used[std::size_t(dim)] = true;
    } else {
      const auto it = o.fixed.find(in.key);
      if (it == o.fixed.end()) {
        throw InvalidInput("condition " + c.name() + " reads " + in.key +
                           ", which has neither a range nor a fixed value");
      }
      value = it->second;
    }
    b.dimension.push_back(dim);
    b.fixed.push_back(value);
  }
  for (std::size_t j = 0; j < o.parameters.size(); ++j) {
    if (!used[j]) {
      std::string known;
      for (const auto& in : inputs) known += (known.empty() ? "" : ", ") + in.key;
      throw InvalidInput("condition " + c.name() + " does not apply to parameter " +
                         o.parameters[j].key + " (it reads: " + known + ")");
    }
  }
  return b;
}

template <class S>
std::vector<S> values_of(const Binding& b, const std::vector<S>& box) {
  std::vector<S> v;
  v.reserve(b.dimension.size());
  for (std::size_t i = 0; i < b.dimension.size(); ++i) {
    v.push_back(b.dimension[i] >= 0 ? box[std::size_t(b.dimension[i])] : S(b.fixed[i]));
  }
  return v;
}

std::vector<double> midpoint(const std::vector<Interval>& box) {
  std::vector<double> m;
  m.reserve(box.size());
  for (const auto& x : box) m.push_back(x.mid());
  return m;
}

/// A rigorous check at a point: the condition provably fails there.
bool fails_at(const Condition& c, const Binding& b, const std::vector<double>& point) {
  const std::vector<Interval> p(point.begin(), point.end());
  return c.decide(values_of(b, p)).verdict == Verdict::kFalsified;
}

}  // namespace

std::vector<double> condition_values(const Condition& c, const RegionOptions& o,
                                     const std::vector<double>& point) {
  return values_of(bind(c, o), point);
}

std::vector<Interval> condition_values(const Condition& c, const RegionOptions& o,
                                       const std::vector<Interval>& box) {
  return values_of(bind(c, o), box);
}

namespace {

double relative_volume(const std::vector<Interval>& box, const RegionOptions& o) {
  double v = 1.0;
  for (std::size_t j = 0; j < box.size(); ++j) {
    v *= box[j].width() / (o.parameters[j].hi - o.parameters[j].lo);
  }
  return v;
}

/// The box dimension of the condition's monotone input, or -1 (none, or a fixed value).
int monotone_dimension(const Condition& c, const Binding& b) {
  const auto input = c.monotone_input();
  if (!input || *input >= b.dimension.size()) return -1;
  return b.dimension[*input];
}

/// The leaves one slot's box becomes: the box itself, or for a condition with a monotone input
/// up to three parts of it along that input (falsified, undecided, certified; in that order).
using SlotLeaves = std::vector<RegionLeaf>;

/// Checks a falsified leaf's midpoint (its witness).
void check_falsified(const Condition& c, const Binding& binding, RegionLeaf& leaf) {
  leaf.witness = midpoint(leaf.box);
  if (!fails_at(c, binding, *leaf.witness)) {
    throw NumericalFailure("certify_region: " + c.name() +
                           " falsified a box but not its midpoint (inconsistent)");
  }
}

/// Decides one box into `out` (the work of one slot). `j` is monotone_dimension(c, binding).
void decide_box(const Condition& c, const Binding& binding, const RegionOptions& o, int j,
                const RegionBox& n, SlotLeaves& out) {
  out.clear();
  const auto piece = [&](const std::vector<Interval>& box, BoxDecision d) {
    RegionLeaf leaf;
    leaf.box = box;
    leaf.depth = n.depth;
    leaf.decision = std::move(d);
    leaf.relative_volume = relative_volume(box, o);
    if (leaf.decision.verdict == Verdict::kFalsified) {
      // decide_monotone has already checked its falsified part's midpoint with decide() (its
      // contract, condition.h; tested per condition): the same point decision is not repeated.
      if (j < 0) {
        check_falsified(c, binding, leaf);
      } else {
        leaf.witness = midpoint(leaf.box);
      }
    }
    out.push_back(std::move(leaf));
  };
  if (j < 0) {
    piece(n.box, c.decide(values_of(binding, n.box)));
    return;
  }
  const MonotoneDecision md = c.decide_monotone(values_of(binding, n.box));
  const Interval whole = n.box[std::size_t(j)];
  const double lo = whole.lo(), hi = whole.hi();
  const double f = md.falsified_to, cf = md.certified_from;
  if (!(f < cf)) {
    throw NumericalFailure("certify_region: " + c.name() + " falsified up to " + format_number(f) +
                           " but certified from " + format_number(cf) + " (inconsistent)");
  }
  const auto part = [&](double a, double b) {
    std::vector<Interval> box = n.box;
    box[std::size_t(j)] = Interval(a, b);
    return box;
  };
  // Every box has lo < hi in every dimension (validate(), midpoint splits, and parts of zero
  // width are left out here), so each part below is a proper interval.
  if (f > lo) piece(part(lo, std::min(f, hi)), md.falsified);
  const double mid_lo = std::max(lo, std::min(f, hi)), mid_hi = std::min(cf, hi);
  if (mid_lo < mid_hi) {
    BoxDecision undecided;
    undecided.margins.assign(c.margin_specs().size(),
                             Interval(-std::numeric_limits<double>::infinity(),
                                      std::numeric_limits<double>::infinity()));
    undecided.worst_margin_lo = -std::numeric_limits<double>::infinity();
    piece(part(mid_lo, mid_hi), std::move(undecided));
  }
  if (cf < hi) piece(part(std::max(cf, lo), hi), md.certified);
}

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

/// Bytes of one encode_box record with `dims` dimensions (the smallest size of a counted item).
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

/// What each process sends after deciding its slice of a chunk.
enum class SliceStatus : std::uint8_t { kOk = 0, kFailed = 1 };

/// Decides boxes [first, first + count) of the current level into `decided` (indexed from
/// `first`), sharing the work with the other processes of `exchange` when there are any.
/// Returns whether any process has received a signal.
bool decide_chunk(const Condition& c, const Binding& binding, const RegionOptions& o, int held,
                  const RegionState& s, std::size_t first, std::size_t count,
                  std::vector<SlotLeaves>& decided, const BoxExchange* exchange) {
  ParallelOptions po;
  po.threads = o.threads;
  decided.assign(count, SlotLeaves{});
  const int size = exchange != nullptr ? exchange->size() : 1;
  if (size <= 1) {
    parallel_for(
        long(count),
        [&](long i) {
          decide_box(c, binding, o, held, s.level[first + std::size_t(i)], decided[i]);
        },
        po);
    return interrupt_requested();
  }
  const auto slice_begin = [&](int r) { return count * std::size_t(r) / std::size_t(size); };
  const int rank = exchange->rank();
  const std::size_t lo = slice_begin(rank), hi = slice_begin(rank + 1);
  ByteWriter mine;
  try {
    parallel_for(
        long(hi - lo),
        [&](long i) {
          const std::size_t k = lo + std::size_t(i);
          decide_box(c, binding, o, held, s.level[first + k], decided[k]);
        },
        po);
    mine.put<std::uint8_t>(std::uint8_t(SliceStatus::kOk));
    mine.put<std::uint8_t>(interrupt_requested() ? 1 : 0);
    for (std::size_t k = lo; k < hi; ++k) {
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
  const std::vector<std::string> all = exchange->all_gather(mine.bytes());
  bool stop = false;
  for (int r = 0; r < size; ++r) {
    ByteReader in(all[std::size_t(r)], "the decisions of MPI rank " + std::to_string(r));
    const auto status = SliceStatus(in.get<std::uint8_t>());
    stop = stop || in.get<std::uint8_t>() != 0;
    if (status != SliceStatus::kOk) {
      throw NumericalFailure("MPI rank " + std::to_string(r) + ": " + in.get_string());
    }
    if (r == rank) continue;
    const std::size_t dims = o.parameters.size();
    for (std::size_t k = slice_begin(r); k < slice_begin(r + 1); ++k) {
      const std::size_t pieces = in.get_count(encoded_box_bytes(dims));
      decided[k].resize(pieces);
      for (RegionLeaf& leaf : decided[k]) {
        const RegionBox b = decode_box(in, dims);
        leaf.box = b.box;
        leaf.depth = b.depth;
        leaf.decision = decode_decision(in);
        leaf.relative_volume = relative_volume(leaf.box, o);
        if (leaf.decision.verdict == Verdict::kFalsified) leaf.witness = midpoint(leaf.box);
      }
    }
  }
  return stop;
}

/// Files the decided boxes of a chunk: leaves in order, undecided splittable boxes as two
/// children each, in order (the rule of the file comment). `held` is the dimension of the
/// condition's monotone input (never bisected: its thresholds cut it), or -1.
void file_decided(std::vector<SlotLeaves>& decided, const RegionOptions& o, int held,
                  RegionState& s) {
  const std::size_t dims = o.parameters.size();
  for (SlotLeaves& slot : decided) {
    for (RegionLeaf& leaf : slot) {
      if (leaf.decision.verdict == Verdict::kUndecided) {
        // The dimension of largest relative width; the lowest index on ties.
        std::size_t split = 0;
        double widest = -1.0;
        for (std::size_t j = 0; j < dims; ++j) {
          if (int(j) == held) continue;
          const double rel = leaf.box[j].width() / (o.parameters[j].hi - o.parameters[j].lo);
          if (rel > widest) {
            widest = rel;
            split = j;
          }
        }
        const double cut = leaf.box[split].mid();
        const bool splittable = leaf.depth < o.max_depth && widest > o.min_relative_width &&
                                cut > leaf.box[split].lo() && cut < leaf.box[split].hi();
        if (splittable) {
          RegionBox a{leaf.box, leaf.depth + 1}, b{leaf.box, leaf.depth + 1};
          a.box[split] = Interval(leaf.box[split].lo(), cut);
          b.box[split] = Interval(cut, leaf.box[split].hi());
          s.next.push_back(std::move(a));
          s.next.push_back(std::move(b));
          continue;
        }
      }
      add_leaf_volume(leaf, s.certified_volume, s.falsified_volume, s.undecided_volume);
      s.leaves.push_back(std::move(leaf));
    }
  }
}

}  // namespace

RegionState finished_state(const RegionResult& result) {
  RegionState s;
  s.leaves = result.leaves;
  for (auto& leaf : s.leaves) {
    if (leaf.decision.verdict == Verdict::kUndecided) leaf.witness.reset();  // summaries
  }
  s.boxes_evaluated = result.boxes_evaluated;
  s.seconds = result.seconds;
  s.certified_volume = result.certified_fraction;
  s.falsified_volume = result.falsified_fraction;
  s.undecided_volume = result.undecided_fraction;
  return s;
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
        leaf.witness = midpoint(leaf.box);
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

RegionResult certify_region(const Condition& c, const RegionOptions& o,
                            const RegionRunControl& control) {
  o.validate();
  const Binding binding = bind(c, o);
  const auto start = std::chrono::steady_clock::now();
  RegionResult r;
  r.condition = c.name();
  r.parameters = o.parameters;
  r.margin_specs = c.margin_specs();
  const std::size_t dims = o.parameters.size();

  RegionState s;
  if (control.resume != nullptr) {
    s = *control.resume;
  } else {
    s.level.resize(1);
    for (const auto& p : o.parameters) s.level[0].box.emplace_back(p.lo, p.hi);
  }
  const double seconds_before = s.seconds;
  const auto elapsed = [&] {
    return seconds_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<SlotLeaves> decided;
  const int held = monotone_dimension(c, binding);
  while (!s.finished()) {
    if (s.level_done >= s.level.size()) {
      s.level = std::move(s.next);
      s.next.clear();
      s.level_done = 0;
    }
    const std::size_t count =
        std::min(std::max<std::size_t>(1, control.chunk_boxes), s.level.size() - s.level_done);
    const bool stop =
        decide_chunk(c, binding, o, held, s, s.level_done, count, decided, control.exchange);
    file_decided(decided, o, held, s);
    s.level_done += count;
    s.boxes_evaluated += long(count);
    if (s.level_done >= s.level.size() && !s.next.empty()) {
      s.level = std::move(s.next);  // keep the state small: the finished level is not needed
      s.next.clear();
      s.level_done = 0;
    }
    s.seconds = elapsed();
    if (control.after_chunk) control.after_chunk(s, stop);
    if (stop) throw Interrupted(interrupt_signal() != 0 ? interrupt_signal() : SIGINT);
  }
  r.leaves = std::move(s.leaves);
  r.boxes_evaluated = s.boxes_evaluated;
  ParallelOptions po;
  po.threads = o.threads;

  // Counterexamples inside undecided leaves (midpoint checks), in parallel, slot by slot.
  std::vector<char> has_witness(r.leaves.size(), 0);
  parallel_for(
      long(r.leaves.size()),
      [&](long i) {
        RegionLeaf& leaf = r.leaves[std::size_t(i)];
        if (leaf.decision.verdict != Verdict::kUndecided) return;
        const auto m = midpoint(leaf.box);
        if (fails_at(c, binding, m)) {
          leaf.witness = m;
          has_witness[std::size_t(i)] = 1;
        }
      },
      po);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.leaves.size(); ++i) {
    const RegionLeaf& leaf = r.leaves[i];
    r.counterexamples_in_undecided += has_witness[i];
    add_leaf_volume(leaf, r.certified_fraction, r.falsified_fraction, r.undecided_fraction);
    if (leaf.decision.verdict == Verdict::kCertified && leaf.decision.worst_margin_lo < best) {
      best = leaf.decision.worst_margin_lo;
      r.tightest_certified = i;
    }
  }
  if (!o.reference_point.empty()) {
    PointResult p;
    p.point = o.reference_point;
    p.margins = c.evaluate(values_of(binding, o.reference_point));
    const std::vector<Interval> pi(o.reference_point.begin(), o.reference_point.end());
    const BoxDecision d = c.decide(values_of(binding, pi));
    p.verdict = d.verdict;
    p.margin_enclosures = d.margins;
    r.reference = std::move(p);
  }
  {
    std::vector<std::vector<Interval>> leaf_values;
    std::vector<Verdict> verdicts;
    std::vector<bool> touches;
    for (const auto& leaf : r.leaves) {
      leaf_values.push_back(values_of(binding, leaf.box));
      verdicts.push_back(leaf.decision.verdict);
      bool t = false;
      for (std::size_t j = 0; j < dims; ++j) {
        t = t || leaf.box[j].lo() <= o.parameters[j].lo || leaf.box[j].hi() >= o.parameters[j].hi;
      }
      touches.push_back(t);
    }
    r.summary = c.summarize(leaf_values, verdicts, touches);
  }
  r.seconds = elapsed();
  return r;
}

RecheckResult recheck_certified(const Condition& c, const RegionOptions& o,
                                const RegionResult& result, long precision_bits) {
  const Binding binding = bind(c, o);
  RecheckResult out;
  out.precision_bits = precision_bits;
  std::vector<char> ok(result.leaves.size(), 1);
  ParallelOptions po;
  po.threads = o.threads;
  parallel_for(
      long(result.leaves.size()),
      [&](long i) {
        const RegionLeaf& leaf = result.leaves[std::size_t(i)];
        if (leaf.decision.verdict != Verdict::kCertified) return;
        std::vector<MpfiInterval> box;
        for (const auto& x : leaf.box) box.emplace_back(x, precision_bits);
        std::vector<MpfiInterval> values;
        for (std::size_t k = 0; k < binding.dimension.size(); ++k) {
          values.push_back(binding.dimension[k] >= 0 ? box[std::size_t(binding.dimension[k])]
                                                     : MpfiInterval(binding.fixed[k]));
        }
        ok[std::size_t(i)] = c.decide(values).verdict == Verdict::kCertified;
        box.clear();
        values.clear();
        release_mpfr_thread_caches();  // this job may run on a worker thread that then exits
      },
      po);
  for (std::size_t i = 0; i < result.leaves.size(); ++i) {
    if (result.leaves[i].decision.verdict != Verdict::kCertified) continue;
    ++out.certified_boxes;
    if (ok[i]) {
      ++out.agreed;
    } else {
      out.disagreements.push_back(i);
    }
  }
  return out;
}

}  // namespace qc
