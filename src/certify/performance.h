// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The `performance` condition of `quadcert gain-region`: a metric of a `simulate` run (a
/// summary.json key, sim/run_metrics.h) against a bound, judged by SIMULATION at the centres of
/// a grid of samples_per_axis cells per box dimension. Never certified: a box ends
/// `holds-on-samples` (every sample satisfied the bound; the number of samples is reported) or
/// `falsified` (a sample violated it, or the run diverged there: that point is the witness, with
/// a replay command). What happens between samples is not known.

#include <functional>
#include <limits>
#include <map>
#include <string>

#include "certify/region.h"

namespace qc {

/// Settings of the performance condition (config table [performance]).
struct PerformanceSettings {
  std::string metric;  ///< a summary.json metric name (run_metrics)
  double bound = std::numeric_limits<double>::quiet_NaN();  ///< in the metric's unit
  bool at_most = true;          ///< metric <= bound holds (false: metric >= bound)
  int samples_per_axis = 5;     ///< grid cells per box dimension, >= 1
  long max_simulations = 1000;  ///< refuse more samples than this (samples_per_axis^dims)
  /// Runs the scenario with the given values of the box keys and returns the run's metrics by
  /// name and whether it diverged ("diverged" = 1). Set by the config reader (it knows the
  /// scenario); throws InvalidInput for a value the scenario rejects.
  std::function<std::map<std::string, double>(const std::map<std::string, double>&)> simulate;
  /// Throws InvalidInput naming the key (performance.metric, performance.bound, ...) and the
  /// allowed values, for `dims` box dimensions.
  void validate(std::size_t dims) const;
};

/// Judges the bound at the grid's cell centres (in parallel, results independent of the thread
/// count) and at the reference point. Leaves are the grid cells, verdict holds-on-samples or
/// falsified; certified_fraction is 0; falsified_fraction is the cells' volume where a sample
/// violated; undecided_fraction the rest. summary: samples, violations, holds_on_samples (1/0).
RegionResult sample_performance(const PerformanceSettings& settings, const RegionOptions& options);

/// The claim text of the performance condition under `settings`.
std::string performance_claim(const PerformanceSettings& settings);

}  // namespace qc
