// SPDX-License-Identifier: MIT
/// @file
/// Nanoseconds per update of each estimator of estimators/estimator.h (Google Benchmark).
/// Inputs vary realistically: a 1024-sample loop of a measured rate (5 Hz sine of 0.2 rad/s
/// plus Gaussian noise of 0.01 rad/s, so fal is evaluated on both sides of δ1) and a torque
/// (±0.02 N·m). Run: ./build-estimators/estimator_bench --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "quadcert/control/eso.h"
#include "quadcert/estimators/estimator.h"

namespace {

constexpr std::size_t kInputs = 1024;  // power of two: index by mask, fits in L1

struct Inputs {
  std::vector<double> y, u;
  Inputs() : y(kInputs), u(kInputs) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (std::size_t k = 0; k < kInputs; ++k) {
      const double t = 0.001 * static_cast<double>(k);
      y[k] = 0.2 * std::sin(2.0 * 3.141592653589793 * 5.0 * t) + noise(rng);
      u[k] = 0.02 * std::cos(2.0 * 3.141592653589793 * 3.0 * t);
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_EstimatorUpdate(benchmark::State& state) {
  qc::EstimatorOptions o;
  o.kind = static_cast<qc::EstimatorKind>(state.range(0));
  auto est = qc::make_estimator(o);
  est->reset(0.0, 0.0);
  const auto& in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    est->update(in.y[k], in.u[k]);
    k = (k + 1) & (kInputs - 1);
    double z2 = est->z2();
    benchmark::DoNotOptimize(z2);
  }
  state.SetLabel(est->name());
}
BENCHMARK(BM_EstimatorUpdate)
    ->Arg(static_cast<int>(qc::EstimatorKind::kNonlinearEuler))
    ->Arg(static_cast<int>(qc::EstimatorKind::kNonlinearHeun))
    ->Arg(static_cast<int>(qc::EstimatorKind::kLinearEuler))
    ->Arg(static_cast<int>(qc::EstimatorKind::kLinearZoh));

/// The simulator's qc::NonlinearEso called directly (no virtual call): the interface's cost.
void BM_NonlinearEsoDirect(benchmark::State& state) {
  qc::NonlinearEso eso(qc::EsoGains{}, 0.001);
  const auto& in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    eso.update(in.y[k], in.u[k]);
    k = (k + 1) & (kInputs - 1);
    double z2 = eso.z2();
    benchmark::DoNotOptimize(z2);
  }
}
BENCHMARK(BM_NonlinearEsoDirect);

/// fal alone, inside and outside its linear region (the pow calls dominate the ESO update).
void BM_Fal(benchmark::State& state) {
  const double scale = state.range(0) == 0 ? 0.001 : 1.0;  // |e| < δ1 = 0.01, or > δ1
  const auto& in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    double v = qc::fal(scale * in.y[k], 0.5, 0.01);
    k = (k + 1) & (kInputs - 1);
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(state.range(0) == 0 ? "linear region" : "outside");
}
BENCHMARK(BM_Fal)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
