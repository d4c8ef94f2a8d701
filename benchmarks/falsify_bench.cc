// SPDX-License-Identifier: MIT
/// @file
/// The worst-case search per method on the two problems with analytic worst cases
/// (proofs/worst_case.md): the x error system under |d| <= 2 m/s² (5 pieces, 40 s, h = 0.02 s;
/// supremum tan(D/m)/k) and the roll inner loop's |e1| under |ω| <= 1000 rad/s³ (4 pieces,
/// 0.3 s; supremum W/β2'). Counters: evaluations per second (one simulation each) and the
/// evaluations a method needed to reach 99 % of the analytic worst case (-1: not reached within
/// the budget of 300). Also the Ipopt transcription of the x error system over 20 s with 2000
/// intervals (one control per RK4 step).

#include <benchmark/benchmark.h>

#include <cmath>

#include "quadcert/falsify/search.h"
#include "quadcert/falsify/transcription.h"

namespace {

constexpr long kBudget = 300;

qc::FalsifyProblem position_problem() {
  qc::FalsifyProblem p;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = 5;
  p.error.step_s = 0.02;
  p.error.horizon_s = 40.0;
  p.validate();
  return p;
}

qc::FalsifyProblem eso_problem() {
  qc::FalsifyProblem p;
  p.system = qc::FalsifySystem::kInnerLoop;
  p.objective = qc::FalsifyObjective::kPeakEsoError;
  p.disturbance.bound = 1000.0;
  p.disturbance.pieces = 4;
  p.inner.horizon_s = 0.3;
  p.inner.settle_s = 0.1;
  p.validate();
  return p;
}

double supremum(const qc::FalsifyProblem& p) {
  if (p.system == qc::FalsifySystem::kErrorSystem)
    return std::tan(p.disturbance.bound / p.error.gains.m) / p.error.gains.k;
  const auto& g = p.inner.params.eso;
  return p.disturbance.bound / (g.beta2 * std::pow(g.delta1, g.alpha - 1.0));
}

void run(benchmark::State& state, const qc::FalsifyProblem& p, qc::FalsifyMethod m) {
  qc::SearchOptions o;
  o.budget = kBudget;
  o.threads = 1;
  const double target = 0.99 * supremum(p);
  long evals = 0, to99 = -1;
  double wall = 0.0, best = 0.0;
  for (auto _ : state) {
    const qc::MethodResult r = qc::run_method(p, m, o);
    evals += r.evaluations;
    wall += r.wall_time_s;
    best = r.best_value;
    to99 = -1;
    for (const auto& h : r.history) {
      if (h.best_value >= target) {
        to99 = h.evaluations;
        break;
      }
    }
  }
  state.counters["evaluations_per_s"] = wall > 0.0 ? double(evals) / wall : 0.0;
  state.counters["evaluations_to_99pct"] = double(to99);
  state.counters["best_over_supremum"] = best / supremum(p);
}

void BM_PositionWorstCase(benchmark::State& state) {
  run(state, position_problem(), qc::all_falsify_methods()[std::size_t(state.range(0))]);
  state.SetLabel(qc::to_string(qc::all_falsify_methods()[std::size_t(state.range(0))]));
}
BENCHMARK(BM_PositionWorstCase)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_EsoWorstCase(benchmark::State& state) {
  run(state, eso_problem(), qc::all_falsify_methods()[std::size_t(state.range(0))]);
  state.SetLabel(qc::to_string(qc::all_falsify_methods()[std::size_t(state.range(0))]));
}
BENCHMARK(BM_EsoWorstCase)->DenseRange(0, 6)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_IpoptTranscription2000Intervals(benchmark::State& state) {
  qc::FalsifyProblem p;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = 2000;
  p.error.step_s = 0.01;
  p.error.horizon_s = 20.0;
  p.validate();
  qc::TranscriptionResult r;
  for (auto _ : state) {
    r = qc::transcribe_worst_case(p);
    benchmark::DoNotOptimize(r);
  }
  state.counters["iterations"] = double(r.iterations);
  state.counters["solved"] = r.solved ? 1.0 : 0.0;
  state.counters["resimulated_over_supremum"] = qc::evaluate(p, r.parameters).value / supremum(p);
  state.SetLabel(r.status);
}
BENCHMARK(BM_IpoptTranscription2000Intervals)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The closed-loop problem of scripts/falsify-table.sh: paper-sim for 20 s, force x
/// piecewise-constant |F| <= 0.25 N on 8 pieces, spec rms_position_error_after_10s_m <= 0.045.
qc::FalsifyProblem closed_loop_problem() {
  qc::FalsifyProblem p;
  p.system = qc::FalsifySystem::kClosedLoop;
  p.objective = qc::FalsifyObjective::kSpec;
  p.closed.scenario.duration_s = 20.0;
  p.closed.spec = qc::parse_threshold_spec("rms_position_error_after_10s_m<=0.045");
  p.disturbance.bound = 0.25;
  p.disturbance.pieces = 8;
  p.validate();
  return p;
}

double metric_of(const qc::Evaluation& ev) {
  for (const auto& [k, v] : ev.extras)
    if (k == "metric_value") return v;
  return std::nan("");
}

/// Counters: evaluations per second, evaluations to the first violation of the spec and to 99 %
/// of the metric under the constant force F = -D (the error system's worst case,
/// proofs/worst_case.md B; -1: not within the budget of 100), best metric over that value.
void BM_ClosedLoopSpec(benchmark::State& state) {
  const qc::FalsifyProblem p = closed_loop_problem();
  const qc::FalsifyMethod m = qc::all_falsify_methods()[std::size_t(state.range(0))];
  const double corner =
      metric_of(qc::evaluate(p, std::vector<double>(std::size_t(p.disturbance.pieces), -0.25)));
  // -robustness at 99 % of the corner's metric: bound - 0.99 * corner, negated.
  const double target = 0.99 * corner - p.closed.spec.bound;
  qc::SearchOptions o;
  o.budget = 100;
  o.threads = 1;
  qc::MethodResult r;
  for (auto _ : state) r = qc::run_method(p, m, o);
  long to99 = -1, to_falsify = -1;
  for (const auto& h : r.history) {
    if (to_falsify < 0 && h.best_value > 0.0) to_falsify = h.evaluations;
    if (to99 < 0 && h.best_value >= target) to99 = h.evaluations;
  }
  state.counters["evaluations_per_s"] =
      r.wall_time_s > 0.0 ? double(r.evaluations) / r.wall_time_s : 0.0;
  state.counters["evaluations_to_99pct"] = double(to99);
  state.counters["evaluations_to_falsify"] = double(to_falsify);
  state.counters["best_metric_over_corner"] = metric_of(r.best) / corner;
  state.SetLabel(qc::to_string(m));
}
// ipopt (index 5) does not apply to the closed loop.
BENCHMARK(BM_ClosedLoopSpec)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
