// SPDX-License-Identifier: MIT
// The paper-sim run (§5.1: 40 s at T = 1 ms, default integrator RK4 with 1 substep, trajectory
// log decimated by 10). Reports simulated seconds per wall-clock second ("realtime_factor").
//   ./build/simulate_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "quadcert/scenario/scenario.h"
#include "quadcert/sim/closed_loop.h"

namespace {

void run(benchmark::State& state, qc::Scenario scenario) {
  double simulated = 0.0;
  for (auto _ : state) {
    const auto r = qc::simulate(scenario);
    benchmark::DoNotOptimize(r.log.data());
    simulated += r.simulated_s;
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_PaperSimAdrc(benchmark::State& state) { run(state, qc::paper_sim_scenario()); }

void BM_PaperSimPid(benchmark::State& state) {
  auto s = qc::paper_sim_scenario();
  s.controller = qc::AttitudeControllerKind::kPid;
  run(state, s);
}

void BM_PaperSimAdrcDopri5(benchmark::State& state) {
  auto s = qc::paper_sim_scenario();
  s.integrator.method = qc::IntegratorMethod::kDopri5;
  s.integrator.abs_tol = 1e-9;
  s.integrator.rel_tol = 1e-9;
  run(state, s);
}

}  // namespace

BENCHMARK(BM_PaperSimAdrc)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSimPid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSimAdrcDopri5)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
