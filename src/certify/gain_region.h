// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The gain-region analysis: one or more conditions (certify/conditions.h) decided over one box
/// of named parameters, the rigorous ones by the branch and bound of certify/region.h, the
/// simulated ones (ConditionKind::kSimulated) by the grid of certify/sampled_region.h. Options
/// come from a config file or a preset (scenario/gain_region_toml.h); reports are written by
/// report/gain_region_report.h; a run's state is encoded by certify/checkpoint_codec.h.

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/region.h"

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
  /// The paper's sets of values of the scenario keys (the built-in paper scenarios': §5.1's
  /// simulation and §5.2's experiment, Tables 1 and 2 and their T), to tell whether a
  /// condition's reference point is the paper's; empty: it is called the reference point. Not
  /// part of the configuration (it changes no result).
  std::vector<std::map<std::string, double>> paper_values;
  /// What the conditions are built for (axes; the performance condition's settings).
  ConditionSettings settings;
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
  /// Per condition, the value of every input it reads that is not a box dimension (the
  /// scenario's, its own default or the config's [values]), in inputs() order: with the box
  /// they are everything the condition was evaluated at.
  std::vector<std::vector<std::pair<std::string, double>>> fixed_inputs;
  /// Per condition, whether its reference point, with its fixed inputs, is the paper's: every
  /// scenario key it reads equals one set of options.paper_values.
  std::vector<bool> reference_is_papers;
};

/// The fixed (non-box) inputs of `condition` under `options` (GainRegionResult::fixed_inputs).
std::vector<std::pair<std::string, double>> fixed_inputs_of(const Condition& condition,
                                                            const GainRegionOptions& options);
/// Whether the reference point of `condition` under `options` is the paper's
/// (GainRegionResult::reference_is_papers).
bool reference_is_papers(const Condition& condition, const GainRegionOptions& options);

/// The resumable state of a run: one RegionState per condition started, in options order
/// (all but the last finished).
struct GainRegionState {
  std::vector<RegionState> conditions;
};

/// How run_gain_region runs (none of it changes the result).
struct GainRegionRunControl {
  /// Continue from this state (a checkpoint of the same options).
  const GainRegionState* resume = nullptr;
  /// Processes sharing the work (MPI); nullptr: this process alone.
  const BoxExchange* exchange = nullptr;
  /// Called after every chunk of boxes (certify/region.h) with the index of the condition
  /// being decided and the state of every condition started (the finished ones and this
  /// one); `stopping`: a signal was received, qc::Interrupted follows.
  std::function<void(std::size_t condition, const std::vector<const RegionState*>& states,
                     bool stopping)>
      after_chunk{};
  /// Run the MPFI recheck (options.recheck) in this process (false on MPI ranks other than 0,
  /// which write nothing).
  bool recheck_here = true;
};

/// Decides every condition over the box. Throws InvalidInput on bad options (before any work)
/// or a resume state that does not fit them, qc::Interrupted after a signal (at a chunk
/// boundary, after control.after_chunk saw the state).
GainRegionResult run_gain_region(const GainRegionOptions& options,
                                 const GainRegionRunControl& control = {});

/// The RegionOptions of one condition under `options` (units, fixed values, reference point).
RegionOptions region_options_for(const Condition& condition, const GainRegionOptions& options);

}  // namespace qc
