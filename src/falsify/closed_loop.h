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
///
/// Or a requirement in signal temporal logic (falsify/stl.h), for example
/// "G[3,20] (position_error_m <= 0.05)": `spec` text that is not METRIC<=BOUND / METRIC>=BOUND
/// with METRIC a name that is no STL signal is read as a formula over stl_signal_names()
/// (every column of trajectory.csv but t_s, and derived ones). Its signals are sampled at
/// every controller sample t_k = kT the simulation's metrics cover (SimulationOptions::observer:
/// k = 0 .. N - 1 with N = duration_s / T, the instants at which the controller acts;
/// trajectory.csv keeps every output.decimation-th of them), ρ is the formula's robustness at
/// t = 0, and the formula's horizon must be at most the last sample's time (N - 1)·T, so that
/// no window is cut by the trace end (G[0,20] needs horizon_s > 20, for example 20.01). The
/// objective is -ρ as for the threshold form.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/falsify/disturbance_class.h"
#include "quadcert/falsify/stl.h"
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

/// The signals an STL requirement may read: every column of trajectory.csv (report/
/// trajectory_csv.h) but t_s, with the same names and values, then the derived tilt_rad and
/// tilt_deg (the angle between body z and earth z), horizontal_error_m (the norm of x_err_m,
/// y_err_m), rotor_speed_min_rad_s and rotor_speed_max_rad_s.
const std::vector<std::string>& stl_signal_names();
/// How to read signal `name` (one of stl_signal_names()) from a record. Throws InvalidInput
/// for an unknown name.
std::function<double(const SampleRecord&)> stl_signal(const std::string& name);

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
  /// An STL requirement; when set it replaces `spec` (the threshold form).
  std::optional<StlFormula> requirement{};
  std::string requirement_name;  ///< a label for reports (a problem file's [requirement] name)
  /// The requirement as given: the formula's text, or spec.text().
  std::string spec_text() const;
  /// Throws InvalidInput for a bad scenario, an empty selection (no channel and no variable),
  /// a variable given twice, or a formula whose horizon exceeds duration_s or one of whose
  /// intervals holds no sample instant.
  void validate() const;
};

/// Reads the `spec` setting into `s`: "METRIC<=BOUND" / "METRIC>=BOUND" (METRIC not an STL
/// signal) as the threshold form, byte for byte as before, anything else as an STL formula.
/// Throws InvalidInput "spec = TEXT: ..." (a formula's errors name the column).
void set_closed_loop_spec(ClosedLoopFalsifySetup& s, const std::string& text);

/// The run a parameter vector makes: the effective scenario (variables applied), the added
/// series, and the simulation. `p` = one class block per channel, then one entry per variable.
struct ClosedLoopFalsifyRun {
  ClosedLoopSetup scenario;
  DisturbanceSeries series;
  SimulationResult result;
  StlTrace trace;  ///< the requirement's signals at every sample (empty without a requirement)
};
/// Simulates the set-up at `p`. Throws InvalidInput if `p` is outside the box.
ClosedLoopFalsifyRun run_closed_loop(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c,
                                     const std::vector<double>& p, bool keep_log);

/// The spec's metric from a run (NaN if not defined).
double spec_metric(const ThresholdSpec& spec, const SimulationResult& result);
/// ρ of the set-up's requirement on a run (the STL robustness, or the threshold form's);
/// NaN when not defined.
double requirement_robustness(const ClosedLoopFalsifySetup& s, const ClosedLoopFalsifyRun& run);

/// Bounds and names of the parameter vector.
std::vector<double> closed_loop_lower(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c);
std::vector<double> closed_loop_upper(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c);
std::vector<std::string> closed_loop_parameter_names(const ClosedLoopFalsifySetup& s,
                                                     const DisturbanceClass& c);

}  // namespace qc
