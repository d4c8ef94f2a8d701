// SPDX-License-Identifier: MIT
#include "quadcert/certify/region.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <set>
#include <stdexcept>

#include "quadcert/certify/box_exchange.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/parallel.h"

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

/// A rigorous check at a point: the condition provably fails there.
bool fails_at(const Condition& c, const Binding& b, const std::vector<double>& point) {
  const std::vector<Interval> p(point.begin(), point.end());
  return c.decide(values_of(b, p)).verdict == Verdict::kFalsified;
}

}  // namespace

std::vector<double> box_midpoint(const std::vector<Interval>& box) {
  std::vector<double> m;
  m.reserve(box.size());
  for (const auto& x : box) m.push_back(x.mid());
  return m;
}

double relative_volume(const std::vector<Interval>& box, const RegionOptions& o) {
  double v = 1.0;
  for (std::size_t j = 0; j < box.size(); ++j) {
    v *= box[j].width() / (o.parameters[j].hi - o.parameters[j].lo);
  }
  return v;
}

std::vector<double> condition_values(const Condition& c, const RegionOptions& o,
                                     const std::vector<double>& point) {
  return values_of(bind(c, o), point);
}

std::vector<Interval> condition_values(const Condition& c, const RegionOptions& o,
                                       const std::vector<Interval>& box) {
  return values_of(bind(c, o), box);
}

namespace {

/// The box dimension of the condition's monotone input, or -1 (none, or a fixed value).
int monotone_dimension(const Condition& c, const Binding& b) {
  const auto input = c.monotone_input();
  if (!input || *input >= b.dimension.size()) return -1;
  return b.dimension[*input];
}

/// Checks a falsified leaf's midpoint (its witness).
void check_falsified(const Condition& c, const Binding& binding, RegionLeaf& leaf) {
  leaf.witness = box_midpoint(leaf.box);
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
        leaf.witness = box_midpoint(leaf.box);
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

/// Decides boxes [first, first + count) of the current level into `decided` (indexed from
/// `first`; the leaves of each box in order: falsified, undecided, certified parts for a
/// monotone condition), sharing the work with the other processes of `exchange` when there are
/// any (certify/box_exchange.h). Returns whether any process has received a signal.
bool decide_chunk(const Condition& c, const Binding& binding, const RegionOptions& o, int held,
                  const RegionState& s, std::size_t first, std::size_t count,
                  std::vector<SlotLeaves>& decided, const BoxExchange* exchange) {
  ParallelOptions po;
  po.threads = o.threads;
  decided.assign(count, SlotLeaves{});
  const auto decide = [&](std::size_t k) {
    decide_box(c, binding, o, held, s.level[first + k], decided[k]);
  };
  if (exchange == nullptr || exchange->size() <= 1) {
    parallel_for(
        long(count), [&](long i) { decide(std::size_t(i)); }, po);
    return interrupt_requested();
  }
  return exchange_decided_slices(*exchange, o, count, decided, [&](ChunkSlice slice) {
    parallel_for(
        long(slice.end - slice.begin), [&](long i) { decide(slice.begin + std::size_t(i)); }, po);
  });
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

RegionResult certify_region(const Condition& c, const RegionOptions& o,
                            const RegionRunControl& control) {
  if (c.kind() != ConditionKind::kRigorous) {
    throw std::logic_error("certify_region: " + c.name() +
                           " is not rigorous (sample_region judges it)");
  }
  o.validate();
  const Binding binding = bind(c, o);
  const auto start = std::chrono::steady_clock::now();
  RegionResult r;
  r.condition = c.name();
  r.kind = c.kind();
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
        const auto m = box_midpoint(leaf.box);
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
