// SPDX-License-Identifier: MIT
/// @file
/// Trajectories checked per second: the idealised x error system (7)-(9) (20 s at 1 ms, V1,
/// its closed-form derivative, the differencing check, all at every sample, nothing stored),
/// single-threaded and the whole check of 10,000 such trajectories on all cores; and one full
/// closed-loop run (10 s of paper-sim) with its V1/V3 analysis.

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>
#include <vector>

#include "lyapunov/lyapunov_check.h"
#include "scenario/scenario.h"

namespace {

void BM_ErrorSystemTrajectory(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  long j = 0;
  for (auto _ : state) {
    const qc::ErrorSystemRun run = qc::error_system_run(s, o, 0, j++ % 256);
    auto st = qc::run_error_system(run, qc::V1Candidate{run.gains});
    benchmark::DoNotOptimize(st);
  }
  state.counters["trajectories_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ErrorSystemTrajectory)->Unit(benchmark::kMillisecond);

/// kErrorSystemLanes (16) trajectories in lockstep on one core (what the checker does per job).
/// Before the SIMD rewrite (scalar lanes, 4 of them): ~88 ns per RK4 step and trajectory; now
/// ~50 ns (8 fast atan and 2 fast log1p per step and lane are ~37 ns of it).
void BM_ErrorSystemLockstepLanes(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  long j = 0;
  for (auto _ : state) {
    qc::ErrorSystemRun runs[qc::kErrorSystemLanes];
    qc::ErrorSystemStats out[qc::kErrorSystemLanes];
    for (int i = 0; i < qc::kErrorSystemLanes; ++i)
      runs[i] = qc::error_system_run(s, o, 0, j++ % 256);
    qc::run_error_system_lanes<qc::kErrorSystemLanes>(runs, qc::V1Candidate{runs[0].gains}, out);
    benchmark::DoNotOptimize(out);
  }
  state.counters["trajectories_per_s"] = benchmark::Counter(
      double(state.iterations()) * qc::kErrorSystemLanes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ErrorSystemLockstepLanes)->Unit(benchmark::kMillisecond);

/// 10,000 idealised x error-system trajectories on all cores (the target: well under 10 s;
/// about 5 s on this machine's two cores, 9.6-15 s before the SIMD rewrite).
void BM_TenThousandErrorSystemTrajectoriesAllCores(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  o.samples = 10000;
  for (auto _ : state) {
    // Only the x axis: run the trajectories through the same worker pool as the checker by
    // selecting the ideal systems and timing the x share (one third of the error-system jobs).
    std::vector<qc::ErrorSystemStats> out(10000);
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    std::atomic<long> next{0};
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < n; ++t) {
      pool.emplace_back([&] {
        // Blocks of kErrorSystemLanes trajectories in lockstep, as the checker runs them.
        constexpr int L = qc::kErrorSystemLanes;
        for (long j; (j = next.fetch_add(L)) < 10000;) {
          qc::ErrorSystemRun runs[L];
          for (int i = 0; i < L; ++i) runs[i] = qc::error_system_run(s, o, 0, j + i);
          qc::run_error_system_lanes<L>(runs, qc::V1Candidate{runs[0].gains}, &out[std::size_t(j)]);
        }
      });
    }
    for (auto& t : pool) t.join();
    benchmark::DoNotOptimize(out);
  }
  state.counters["trajectories_per_s"] =
      benchmark::Counter(10000.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TenThousandErrorSystemTrajectoriesAllCores)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_ClosedLoopTrajectory(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  o.selection = qc::TrajectorySelection::kClosedLoop;
  o.closed_loop_samples = 1;
  o.threads = 1;
  for (auto _ : state) {
    auto r = qc::run_lyapunov_check(s, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["trajectories_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopTrajectory)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
