// SPDX-License-Identifier: MIT
#include "quadcert/certify/performance.h"

#include <cmath>
#include <stdexcept>

#include "quadcert/certify/condition_inputs.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {

namespace {

class PerformanceCondition final : public Condition {
 public:
  explicit PerformanceCondition(PerformanceSettings settings) : s_(std::move(settings)) {}
  std::string name() const override { return "performance"; }
  std::string claim() const override {
    return "simulate's " + s_.metric + (s_.at_most ? " <= " : " >= ") + format_number(s_.bound) +
           ", judged by simulation at the centres of a grid of " +
           std::to_string(s_.samples_per_axis) +
           " cells per dimension: holds-on-samples is no proof between samples";
  }
  std::vector<ConditionInput> inputs() const override {
    std::vector<ConditionInput> in;
    for (const auto& k : s_.keys) {
      in.push_back({k, declared_scenario_key_unit(k), InputSource::kScenario});
    }
    return in;
  }
  ConditionKind kind() const override { return ConditionKind::kSimulated; }
  int samples_per_axis() const override { return s_.samples_per_axis; }
  std::vector<MarginSpec> margin_specs() const override {
    return {{"metric_margin", s_.at_most ? "bound - " + s_.metric : s_.metric + " - bound", false}};
  }
  void check_values(const std::vector<Interval>& values) const override {
    s_.validate(values.size());
  }
  /// The margin at one point: runs the simulation (fails with InvalidInput when the metric is
  /// undefined for the run, e.g. a run shorter than the metric's window).
  std::vector<double> evaluate(const std::vector<double>& values) const override {
    std::map<std::string, double> at;
    for (std::size_t j = 0; j < s_.keys.size(); ++j) at[s_.keys[j]] = values[j];
    const auto metrics = s_.simulate(at);
    const auto diverged = metrics.find("diverged");
    if (diverged != metrics.end() && diverged->second != 0.0) {
      return {-std::numeric_limits<double>::infinity()};  // a diverged run violates every bound
    }
    const auto it = metrics.find(s_.metric);
    if (it == metrics.end()) {
      throw InvalidInput("performance.metric \"" + s_.metric + "\": not a metric of simulate");
    }
    if (!std::isfinite(it->second)) {
      throw InvalidInput("performance.metric \"" + s_.metric +
                         "\" is undefined for this scenario (a run shorter than the metric's "
                         "window?)");
    }
    return {s_.at_most ? s_.bound - it->second : it->second - s_.bound};
  }
  std::vector<Interval> evaluate(const std::vector<Interval>&) const override {
    throw std::logic_error("performance is judged by simulation at points, not on boxes");
  }
  std::vector<MpfiInterval> evaluate(const std::vector<MpfiInterval>&) const override {
    throw std::logic_error("performance is judged by simulation at points, not on boxes");
  }

 private:
  PerformanceSettings s_;
};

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

std::unique_ptr<Condition> make_performance_condition(const PerformanceSettings& settings) {
  return std::make_unique<PerformanceCondition>(settings);
}

PerformanceSettings user_controller_performance(
    const ClosedLoopSetup& setup, const std::string& controller_name, UserControllerAtGains factory,
    std::vector<std::string> keys, const std::string& metric, double bound, bool at_most) {
  if (!factory) {
    throw InvalidInput("user_controller_performance: the factory of \"" + controller_name +
                       "\" is empty");
  }
  if (keys.empty()) {
    throw InvalidInput("user_controller_performance: no keys (the box's gains of \"" +
                       controller_name + "\")");
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[i] == keys[j]) {
        throw InvalidInput("user_controller_performance: key \"" + keys[i] + "\" given twice");
      }
    }
  }
  PerformanceSettings p;
  p.metric = metric;
  p.bound = bound;
  p.at_most = at_most;
  p.keys = std::move(keys);
  ClosedLoopSetup base = setup;
  base.controller = AttitudeControllerKind::kAdrc;  // replaced at each point below
  base.user_controller = {};
  base.validate();
  p.simulate = [base, controller_name, factory](const std::map<std::string, double>& values) {
    ClosedLoopSetup s = base;
    set_user_controller(s, UserControllerFactory(controller_name, [&values, &factory](double T) {
                          return factory(values, T);
                        }));
    SimulationOptions so;
    so.keep_log = false;
    const SimulationResult r = simulate(s, so);
    std::map<std::string, double> out;
    for (const auto& [name, value] : run_metrics(r)) out[name] = value;
    out["diverged"] = r.diverged ? 1.0 : 0.0;
    return out;
  };
  return p;
}

}  // namespace qc
