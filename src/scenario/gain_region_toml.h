// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Configs of `quadcert gain-region`: strict-key TOML read into qc::GainRegionOptions, and the
/// built-in presets (TOML texts read by the same reader). Keys:
///
///   scenario = "paper-sim"            # scenario the fixed values and reference point come from
///   scenario_set = ["attitude.roll.delta1=0.005"]   # overrides of that scenario (its --set)
///   conditions = ["eso-linear-discrete"]            # certify/conditions.h
///   attitude_axes = ["roll"]          # axes the attitude conditions check
///   position_axis = "x"               # axis of v1-decrease
///   max_depth = 24                    # splits along a path, >= 1
///   resolution = 256                  # map grid 1/resolution, >= 1
///   min_relative_width = 0.0009765625 # smallest split width, in (0, 1] (default 1/resolution):
///                                     # undecided boxes split below the pixel (boundary only)
///   [parameters]                      # the box: key = [min, max], min < max (scenario keys:
///                                     # within simulate's rules at both ends and the corners)
///   "attitude.roll.beta1" = [100.0, 4000.0]
///   [values]                          # fixed values of inputs (condition keys or scenario keys)
///   "theorem2_23.m1" = 5.0
///   [reference]                       # the point marked (default: the scenario's; called the
///                                     # paper's only when it is the paper's scenario's)
///   [performance]                     # only with conditions = [..., "performance", ...]
///   metric = "max_xy_axis_error_after_3s_m"   # a summary.json metric (sim/run_metrics.h)
///   bound = 0.02                      # in the metric's unit
///   direction = "at-most"             # or "at-least"
///   samples_per_axis = 5              # grid cells per box dimension (one simulation each)
///   max_simulations = 1000            # refuse samples_per_axis^dims above this (exit 2)
///
/// `--set KEY=VALUE` overrides one key: a top-level key (`max_depth=12`), or an entry of a table
/// (`parameters.attitude.roll.beta1=[0,5000]`, `values.theorem2_23.m1=3`,
/// `performance.bound=0.05`). Every error names the
/// file:line:column (or the --set) and the key.

#include <map>
#include <string>
#include <vector>

#include "quadcert/certify/gain_region.h"
#include "quadcert/core/error.h"

namespace qc {

/// A config that could not be read. what() = "<file>:<line>:<column>: <key>: <problem>".
class GainRegionConfigError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// Resolves the keys `condition` reads against scenario/: every scenario key it declares
/// (InputSource::kScenario) must be a number key of the scenario (`scenario_numbers`, from
/// scenario_numbers()), and every key of its own must have a default (condition_defaults).
/// Throws InvalidInput naming the condition and the key otherwise. The config reader calls it
/// for every configured condition before any work, so a scenario key renamed in scenario/
/// fails at start-up, not inside a run.
void check_condition_keys(const Condition& condition,
                          const std::map<std::string, double>& scenario_numbers);

/// Parses config text; `source` names it in messages.
GainRegionOptions parse_gain_region_config(const std::string& toml_text, const std::string& source,
                                           const std::vector<std::string>& overrides = {});
/// Reads a config file.
GainRegionOptions load_gain_region_config(const std::string& path,
                                          const std::vector<std::string>& overrides = {});
/// Names of the built-in presets.
std::vector<std::string> gain_region_preset_names();
/// The TOML text of a preset; throws GainRegionConfigError (listing the names) if unknown.
std::string gain_region_preset_text(const std::string& name);
/// A preset read by parse_gain_region_config.
GainRegionOptions gain_region_preset(const std::string& name,
                                     const std::vector<std::string>& overrides = {});

}  // namespace qc
