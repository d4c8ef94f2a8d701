// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The gain-region analysis: one or more conditions (certify/conditions.h) decided over one box
/// of named parameters by the branch and bound of certify/region.h. Options come from a config
/// file or a preset (scenario/gain_region_toml.h); reports are written by
/// report/gain_region_report.h.

#include <map>
#include <string>
#include <vector>

#include "certify/conditions.h"
#include "certify/performance.h"
#include "certify/region.h"

namespace qc {

/// Options of run_gain_region.
struct GainRegionOptions {
  std::string source;                   ///< preset name or config path (for reports)
  std::vector<std::string> conditions;  ///< names from condition_names(), in order
  /// The box; units are filled in from the conditions' inputs by run_gain_region.
  std::vector<ParameterRange> parameters;
  /// Values of every input that is not a box dimension: the scenario's numbers, the
  /// conditions' defaults and the config's [values], in that order of precedence (last wins).
  std::map<std::string, double> values;
  /// The point reported as the paper's and cut through by the maps, per box key (default: the
  /// value in `values`, i.e. the scenario's: Tables 1 and 2).
  std::map<std::string, double> reference;
  ConditionSettings settings;
  /// Settings of the `performance` condition (judged by simulation, never certified).
  PerformanceSettings performance;
  int max_depth = 24;  ///< >= 1
  /// The map's pixel grid: a relative width of 1/resolution, >= 1. Also the smallest relative
  /// width of a split box unless min_relative_width is given.
  int resolution = 256;
  /// Smallest relative width to which an undecided box is split, in (0, 1]; 0: 1/resolution.
  /// Below the pixel width only undecided boxes (along the region's boundary) are split, so
  /// this sets how thin the undecided band is without changing the map's grid.
  double min_relative_width = 0.0;
  int threads = 0;       ///< 0: all cores
  bool recheck = false;  ///< re-evaluate every certified box with MPFI (recheck_certified)
  /// Throws InvalidInput (naming the key) on anything run_gain_region would reject: unknown
  /// condition, bad range, a parameter a condition does not read, a missing value, a depth or
  /// resolution < 1.
  void validate() const;
};

/// One condition's result with the options it ran under.
struct GainRegionResult {
  GainRegionOptions options;            ///< with units filled in
  std::vector<RegionResult> regions;    ///< one per condition, in options order
  std::vector<std::string> claims;      ///< Condition::claim() per condition
  std::vector<RecheckResult> rechecks;  ///< per condition when options.recheck, else empty
};

/// Decides every condition over the box. Throws InvalidInput on bad options (before any work).
GainRegionResult run_gain_region(const GainRegionOptions& options);

/// The RegionOptions of one condition under `options` (units, fixed values, reference point).
RegionOptions region_options_for(const Condition& condition, const GainRegionOptions& options);

}  // namespace qc
