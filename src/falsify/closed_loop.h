// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The `closed-loop` system of `quadcert falsify`: qc::simulate (sim/closed_loop.h) on a
/// scenario, with a member of the disturbance class added on selected channels and, optionally,
/// some of the scenario's own parameters as bounded search variables; its objective is `spec`,
/// the robustness of a threshold specification on a metric of summary.json.
///
/// Channels: each of the six inputs "force.x", "force.y", "force.z" (earth-frame external force
/// [N]) and "torque.roll", "torque.pitch", "torque.yaw" (body torque [N·m]) that is selected
/// gets its own member of the class (its own parameter block, the class's bounds in the
/// channel's unit). The member is sampled at the controller's instants t_k = kT and held over
/// [t_k, t_k+1) (sim/disturbance.h DisturbanceSeries), on top of the scenario's disturbances.
///
/// Search variables (each a box [lo, hi] appended to the parameter vector): offsets added to
/// the scenario's initial state ("initial.x", "initial.vx", "initial.roll", "initial.roll_rate",
/// ...) and values that replace the scenario's gust and turbulence parameters
/// ("gust.amplitude.x", "gust.start_s", "gust.duration_s", "turbulence.intensity.x",
/// "turbulence.correlation_time_s").
///
/// Specification "METRIC<=BOUND" or "METRIC>=BOUND", METRIC a name of qc::run_metrics or
/// qc::axis_run_metrics (sim/run_metrics.h: the keys of summary.json, "axes.roll.max_abs_f" for
/// the per-axis ones).
/// Robustness ρ = BOUND - value (<=) or value - BOUND (>=): ρ < 0 means the run violates the
/// spec. The search maximises -ρ, so the objective's value is -ρ and a value > 0 is a
/// counterexample. A run that diverges (sim/closed_loop.h Divergence) violates every spec: its
/// value is kDivergedSpecValue.

#include <limits>
#include <string>
#include <vector>

#include "quadcert/falsify/disturbance_class.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// The objective value of a diverged run: above every finite -ρ a flying run can have, and
/// finite so that every optimiser can compare it.
inline constexpr double kDivergedSpecValue = std::numeric_limits<double>::max();

/// Number of channels: force x, y, z then torque roll, pitch, yaw.
inline constexpr int kClosedLoopChannels = 6;
/// "force.x", ..., "torque.yaw" for 0..5.
const char* closed_loop_channel_name(int channel);
/// "force.x,torque.roll" -> {0, 4}; "none" -> {}. Throws InvalidInput naming an unknown or
/// repeated channel.
std::vector<int> parse_closed_loop_channels(const std::string& text);

/// A threshold specification on a summary metric.
struct ThresholdSpec {
  std::string metric = "max_position_error_after_3s_m";
  bool at_most = true;  ///< true: metric <= bound; false: metric >= bound
  double bound = 0.02;  ///< [metric's unit]
  /// "max_position_error_after_3s_m<=0.02".
  std::string text() const;
  /// ρ for a metric value (NaN stays NaN).
  double robustness(double value) const;
};
/// Parses "METRIC<=BOUND" / "METRIC>=BOUND". Throws InvalidInput naming an unknown metric
/// (listing the allowed ones), a missing relation or a bound that is not a finite number.
ThresholdSpec parse_threshold_spec(const std::string& text);
/// The metric names a spec accepts (run_metrics then axis_run_metrics order).
std::vector<std::string> spec_metric_names();

/// A scenario parameter searched over [lo, hi].
struct SearchVariable {
  std::string name;  ///< one of search_variable_names()
  double lo = 0.0;
  double hi = 0.0;
};
/// The names a search variable may have, with their meaning.
std::vector<std::pair<std::string, std::string>> search_variable_names();
/// "LO,HI" -> {lo, hi}, validated (finite, lo < hi, inside the variable's domain). Throws
/// InvalidInput naming `key`.
SearchVariable parse_search_variable(const std::string& name, const std::string& range,
                                     const std::string& key);

/// The closed-loop set-up of a falsify problem.
struct ClosedLoopFalsifySetup {
  ClosedLoopSetup scenario{};
  std::string scenario_name = "paper-sim";
  std::vector<int> channels{0};  ///< default force.x
  std::vector<SearchVariable> variables{};
  ThresholdSpec spec{};
  /// Throws InvalidInput for a bad scenario, an empty selection (no channel and no variable),
  /// or a variable given twice.
  void validate() const;
};

/// The run a parameter vector makes: the effective scenario (variables applied), the added
/// series, and the simulation. `p` = one class block per channel, then one entry per variable.
struct ClosedLoopFalsifyRun {
  ClosedLoopSetup scenario;
  DisturbanceSeries series;
  SimulationResult result;
};
/// Simulates the set-up at `p`. Throws InvalidInput if `p` is outside the box.
ClosedLoopFalsifyRun run_closed_loop(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c,
                                     const std::vector<double>& p, bool keep_log);

/// The spec's metric from a run (NaN if not defined).
double spec_metric(const ThresholdSpec& spec, const SimulationResult& result);

/// Bounds and names of the parameter vector.
std::vector<double> closed_loop_lower(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c);
std::vector<double> closed_loop_upper(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c);
std::vector<std::string> closed_loop_parameter_names(const ClosedLoopFalsifySetup& s,
                                                     const DisturbanceClass& c);

}  // namespace qc
