// SPDX-License-Identifier: MIT
#include "quadcert/certify/sampled_region.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "quadcert/core/parallel.h"

namespace qc {

namespace {

/// Whether every margin of a point holds by its spec (> 0 strict, >= 0 otherwise; NaN fails).
bool all_hold(const std::vector<double>& margins, const std::vector<MarginSpec>& specs) {
  for (std::size_t i = 0; i < margins.size(); ++i) {
    const bool holds = specs[i].strict ? margins[i] > 0.0 : margins[i] >= 0.0;
    if (!holds) return false;
  }
  return true;
}

/// The decision of a cell (or the reference point) from its margins at the sample.
BoxDecision sample_decision(const Condition& c, const std::vector<double>& margins,
                            const std::vector<MarginSpec>& specs) {
  BoxDecision d;
  d.worst_margin_lo = std::numeric_limits<double>::infinity();
  for (const double m : margins) {
    d.margins.emplace_back(m);
    d.worst_margin_lo = std::min(d.worst_margin_lo, m);
  }
  d.verdict = all_hold(margins, specs) ? c.holds_verdict() : Verdict::kFalsified;
  return d;
}

}  // namespace

RegionResult sample_region(const Condition& c, const RegionOptions& o) {
  if (c.kind() != ConditionKind::kSimulated || c.samples_per_axis() < 1) {
    throw std::logic_error("sample_region: " + c.name() + " is not a simulated condition");
  }
  o.validate();
  {
    std::vector<Interval> box;
    for (const auto& p : o.parameters) box.emplace_back(p.lo, p.hi);
    c.check_values(condition_values(c, o, box));
  }
  const auto start = std::chrono::steady_clock::now();
  const int per_axis = c.samples_per_axis();
  RegionResult r;
  r.condition = c.name();
  r.kind = c.kind();
  r.parameters = o.parameters;
  r.margin_specs = c.margin_specs();
  const std::size_t dims = o.parameters.size();
  long count = 1;
  for (std::size_t j = 0; j < dims; ++j) count *= per_axis;
  r.leaves.resize(std::size_t(count));
  ParallelOptions po;
  po.threads = o.threads;
  const double n = double(per_axis);
  parallel_for(
      count,
      [&](long i) {
        RegionLeaf& leaf = r.leaves[std::size_t(i)];
        std::vector<double> centre;
        long rest = i;
        for (std::size_t j = 0; j < dims; ++j) {
          const long k = rest % per_axis;
          rest /= per_axis;
          const ParameterRange& p = o.parameters[j];
          const double w = (p.hi - p.lo) / n;
          const double lo = p.lo + double(k) * w;
          const double hi = k + 1 == per_axis ? p.hi : p.lo + double(k + 1) * w;
          leaf.box.emplace_back(lo, hi);
          centre.push_back(0.5 * (lo + hi));
        }
        leaf.decision =
            sample_decision(c, c.evaluate(condition_values(c, o, centre)), r.margin_specs);
        if (leaf.decision.verdict == Verdict::kFalsified) leaf.witness = centre;
        leaf.relative_volume = 1.0 / double(count);
      },
      po);
  r.boxes_evaluated = count;
  long violations = 0;
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict == Verdict::kFalsified) {
      ++violations;
      r.falsified_fraction += leaf.relative_volume;
    } else {
      r.undecided_fraction += leaf.relative_volume;
    }
  }
  if (!o.reference_point.empty()) {
    PointResult p;
    p.point = o.reference_point;
    p.margins = c.evaluate(condition_values(c, o, o.reference_point));
    const BoxDecision d = sample_decision(c, p.margins, r.margin_specs);
    p.margin_enclosures = d.margins;
    p.verdict = d.verdict;
    r.reference = std::move(p);
  }
  r.summary["samples"] = double(count);
  r.summary["violations"] = double(violations);
  r.summary["holds_on_samples"] = violations == 0 ? 1.0 : 0.0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace qc
