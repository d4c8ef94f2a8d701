// SPDX-License-Identifier: MIT
#include "certify/region.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/format.h"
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

struct Node {
  std::vector<Interval> box;
  int depth = 0;
};

}  // namespace

std::vector<double> condition_values(const Condition& c, const RegionOptions& o,
                                     const std::vector<double>& point) {
  return values_of(bind(c, o), point);
}

std::vector<Interval> condition_values(const Condition& c, const RegionOptions& o,
                                       const std::vector<Interval>& box) {
  return values_of(bind(c, o), box);
}

RegionResult certify_region(const Condition& c, const RegionOptions& o) {
  o.validate();
  const Binding binding = bind(c, o);
  const auto start = std::chrono::steady_clock::now();
  RegionResult r;
  r.condition = c.name();
  r.parameters = o.parameters;
  r.margin_specs = c.margin_specs();
  const std::size_t dims = o.parameters.size();

  std::vector<Node> level(1);
  for (const auto& p : o.parameters) level[0].box.emplace_back(p.lo, p.hi);
  ParallelOptions po;
  po.threads = o.threads;
  while (!level.empty()) {
    std::vector<RegionLeaf> decided(level.size());
    parallel_for(
        long(level.size()),
        [&](long i) {
          const Node& n = level[std::size_t(i)];
          RegionLeaf& leaf = decided[std::size_t(i)];
          leaf.box = n.box;
          leaf.depth = n.depth;
          leaf.decision = c.decide(values_of(binding, n.box));
          leaf.relative_volume = 1.0;
          for (std::size_t j = 0; j < dims; ++j) {
            leaf.relative_volume *= n.box[j].width() / (o.parameters[j].hi - o.parameters[j].lo);
          }
          if (leaf.decision.verdict == Verdict::kFalsified) {
            leaf.witness = midpoint(n.box);
            if (!fails_at(c, binding, *leaf.witness)) {
              throw NumericalFailure("certify_region: " + c.name() +
                                     " falsified a box but not its midpoint (inconsistent)");
            }
          }
        },
        po);
    r.boxes_evaluated += long(level.size());
    std::vector<Node> next;
    for (std::size_t i = 0; i < level.size(); ++i) {
      RegionLeaf& leaf = decided[i];
      if (leaf.decision.verdict == Verdict::kUndecided) {
        // The dimension of largest relative width; the lowest index on ties.
        std::size_t split = 0;
        double widest = -1.0;
        for (std::size_t j = 0; j < dims; ++j) {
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
          Node a{leaf.box, leaf.depth + 1}, b{leaf.box, leaf.depth + 1};
          a.box[split] = Interval(leaf.box[split].lo(), cut);
          b.box[split] = Interval(cut, leaf.box[split].hi());
          next.push_back(std::move(a));
          next.push_back(std::move(b));
          continue;
        }
      }
      r.leaves.push_back(std::move(leaf));
    }
    level = std::move(next);
  }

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
    switch (leaf.decision.verdict) {
      case Verdict::kCertified:
        r.certified_fraction += leaf.relative_volume;
        if (leaf.decision.worst_margin_lo < best) {
          best = leaf.decision.worst_margin_lo;
          r.tightest_certified = i;
        }
        break;
      case Verdict::kFalsified:
        r.falsified_fraction += leaf.relative_volume;
        break;
      default:
        r.undecided_fraction += leaf.relative_volume;
        break;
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
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
