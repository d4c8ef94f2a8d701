// SPDX-License-Identifier: MIT
#include "certify/performance.h"

#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/parallel.h"

namespace qc {

namespace {

/// Metric margin at one point: bound - metric (at most) or metric - bound (at least); -inf when
/// the run diverged (a diverged run violates every performance bound). Throws InvalidInput when
/// the metric is undefined for the run (e.g. a run shorter than the metric's window).
double margin_at(const PerformanceSettings& s, const std::vector<ParameterRange>& params,
                 const std::vector<double>& point) {
  std::map<std::string, double> values;
  for (std::size_t j = 0; j < params.size(); ++j) values[params[j].key] = point[j];
  const auto metrics = s.simulate(values);
  const auto diverged = metrics.find("diverged");
  if (diverged != metrics.end() && diverged->second != 0.0) {
    return -std::numeric_limits<double>::infinity();
  }
  const auto it = metrics.find(s.metric);
  if (it == metrics.end()) {
    throw InvalidInput("performance.metric \"" + s.metric + "\": not a metric of simulate");
  }
  if (!std::isfinite(it->second)) {
    throw InvalidInput("performance.metric \"" + s.metric +
                       "\" is undefined for this scenario (a run shorter than the metric's "
                       "window?)");
  }
  return s.at_most ? s.bound - it->second : it->second - s.bound;
}

}  // namespace

void PerformanceSettings::validate(std::size_t dims) const {
  if (metric.empty()) {
    throw InvalidInput("performance.metric: not given (a summary.json metric of simulate)");
  }
  if (!std::isfinite(bound)) {
    throw InvalidInput("performance.bound: " + format_number(bound) + " must be a finite number");
  }
  require(samples_per_axis >= 1, "performance.samples_per_axis", samples_per_axis, ">= 1");
  require(max_simulations >= 1, "performance.max_simulations", max_simulations, ">= 1");
  double total = 1.0;
  for (std::size_t i = 0; i < dims; ++i) total *= double(samples_per_axis);
  if (total > double(max_simulations)) {
    throw InvalidInput(
        "performance.samples_per_axis: " + std::to_string(samples_per_axis) + "^" +
        std::to_string(dims) + " = " + format_number(total) +
        " simulations exceed performance.max_simulations = " + std::to_string(max_simulations));
  }
  if (!simulate) throw InvalidInput("performance: no scenario to simulate");
}

std::string performance_claim(const PerformanceSettings& s) {
  return "simulate's " + s.metric + (s.at_most ? " <= " : " >= ") + format_number(s.bound) +
         ", judged by simulation at the centres of a grid of " +
         std::to_string(s.samples_per_axis) +
         " cells per dimension: holds-on-samples is no proof between samples";
}

RegionResult sample_performance(const PerformanceSettings& s, const RegionOptions& o) {
  o.validate();
  s.validate(o.parameters.size());
  const auto start = std::chrono::steady_clock::now();
  RegionResult r;
  r.condition = "performance";
  r.parameters = o.parameters;
  r.margin_specs = {
      {"metric_margin", s.at_most ? "bound - " + s.metric : s.metric + " - bound", false}};
  const std::size_t dims = o.parameters.size();
  long count = 1;
  for (std::size_t j = 0; j < dims; ++j) count *= s.samples_per_axis;
  r.leaves.resize(std::size_t(count));
  ParallelOptions po;
  po.threads = o.threads;
  const double n = double(s.samples_per_axis);
  parallel_for(
      count,
      [&](long i) {
        RegionLeaf& leaf = r.leaves[std::size_t(i)];
        std::vector<double> centre;
        long rest = i;
        for (std::size_t j = 0; j < dims; ++j) {
          const long k = rest % s.samples_per_axis;
          rest /= s.samples_per_axis;
          const ParameterRange& p = o.parameters[j];
          const double w = (p.hi - p.lo) / n;
          const double lo = p.lo + double(k) * w;
          const double hi = k + 1 == s.samples_per_axis ? p.hi : p.lo + double(k + 1) * w;
          leaf.box.emplace_back(lo, hi);
          centre.push_back(0.5 * (lo + hi));
        }
        const double m = margin_at(s, o.parameters, centre);
        leaf.decision.margins = {Interval(m)};
        leaf.decision.worst_margin_lo = m;
        leaf.decision.verdict = m >= 0.0 ? Verdict::kHoldsOnSamples : Verdict::kFalsified;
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
    const double m = margin_at(s, o.parameters, o.reference_point);
    p.margins = {m};
    p.margin_enclosures = {Interval(m)};
    p.verdict = m >= 0.0 ? Verdict::kHoldsOnSamples : Verdict::kFalsified;
    r.reference = std::move(p);
  }
  r.summary["samples"] = double(count);
  r.summary["violations"] = double(violations);
  r.summary["holds_on_samples"] = violations == 0 ? 1.0 : 0.0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace qc
