// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The `performance` condition of `quadcert gain-region`: a metric of a `simulate` run (a
/// summary.json key, sim/run_metrics.h) against a bound, judged by SIMULATION
/// (ConditionKind::kSimulated) at the centres of a grid of samples_per_axis cells per box
/// dimension (certify/sampled_region.h). Never certified: a box ends `holds-on-samples` (every
/// sample satisfied the bound; the number of samples is reported) or `falsified` (a sample
/// violated it, or the run diverged there: that point is the witness, with a replay command).
/// What happens between samples is not known.
///
/// Its inputs are the scenario keys it varies (the box's keys): a point's margin is
/// bound - metric (at most) or metric - bound (at least) of the run at those values, -inf when
/// the run diverged. It has no interval evaluation (it is never decided on a box).

#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"
#include "quadcert/control/user_attitude.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// Settings of the performance condition (config table [performance]).
struct PerformanceSettings {
  std::string metric;  ///< a summary.json metric name (run_metrics)
  double bound = std::numeric_limits<double>::quiet_NaN();  ///< in the metric's unit
  bool at_most = true;          ///< metric <= bound holds (false: metric >= bound)
  int samples_per_axis = 5;     ///< grid cells per box dimension, >= 1
  long max_simulations = 1000;  ///< refuse more samples than this (samples_per_axis^dims)
  /// The scenario keys it varies, in the box's order (the config reader sets them from the
  /// box: the condition applies to scenario keys only).
  std::vector<std::string> keys;
  /// Runs the scenario with the given values of the box keys and returns the run's metrics by
  /// name and whether it diverged ("diverged" = 1). Set by the config reader (it knows the
  /// scenario); throws InvalidInput for a value the scenario rejects.
  std::function<std::map<std::string, double>(const std::map<std::string, double>&)> simulate;
  /// Throws InvalidInput naming the key (performance.metric, performance.bound, ...) and the
  /// allowed values, for `dims` box dimensions.
  void validate(std::size_t dims) const;
};

/// The performance condition under `settings` (checked when its values are: check_values).
std::unique_ptr<Condition> make_performance_condition(const PerformanceSettings& settings);

/// A user's attitude controller at one point of a gain-region box: `gains` holds the box's
/// keys (the user's own names, e.g. "ladrc.controller_bandwidth_rad_s") and the point's
/// values, `sample_period_s` the set-up's T [s]. Must be safe to call from several threads
/// (gain-region samples on every core); may throw InvalidInput naming a key.
using UserControllerAtGains = std::function<std::unique_ptr<UserAttitudeController>(
    const std::map<std::string, double>& gains, double sample_period_s)>;

/// The performance condition on a user's attitude controller (control/user_attitude.h),
/// decided by a program of the user's through the library (`quadcert gain-region` reads
/// only config files and loads no code): settings whose `simulate` runs `setup` with the
/// controller `factory(point, T)` in place of its own attitude controller (everything else is
/// `setup`'s) and returns the run's metrics (sim/run_metrics.h) and "diverged". `keys` are
/// the box's keys in its order (passed to `factory`, none of them a scenario key);
/// `controller_name` labels the runs' summaries. Put the settings in
/// GainRegionOptions::settings.performance with conditions = {"performance"} and the box in
/// GainRegionOptions::parameters, then qc::run_gain_region (certify/gain_region.h). Throws
/// InvalidInput for an empty factory, no keys, or a key given twice.
PerformanceSettings user_controller_performance(
    const ClosedLoopSetup& setup, const std::string& controller_name, UserControllerAtGains factory,
    std::vector<std::string> keys, const std::string& metric, double bound, bool at_most = true);

}  // namespace qc
