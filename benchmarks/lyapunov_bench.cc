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

#include "quadcert/lyapunov/error_system_block.h"
#include "quadcert/lyapunov/lyapunov_check.h"
#include "quadcert/scenario/scenario.h"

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

/// The path a benchmark argument names: 0 SSE2, 1 AVX2 (skipped where the processor lacks it).
bool select_path(benchmark::State& state, qc::SimdPath& path) {
  path = state.range(0) == 0 ? qc::SimdPath::kSse2 : qc::SimdPath::kAvx2;
  if (path == qc::SimdPath::kAvx2 && !qc::simd_avx2_available()) {
    state.SkipWithError("no AVX2 on this processor");
    return false;
  }
  return true;
}

/// kErrorSystemLanes (16) trajectories in lockstep on one core (what the checker does per job),
/// on SSE2 (argument 0: packs of 2 lanes) and AVX2 (argument 1: packs of 4). Before the SIMD
/// rewrite (scalar lanes, 4 of them): ~88 ns per RK4 step and trajectory; on SSE2 ~50 ns (8 fast
/// atan and 2 fast log1p per step and lane are ~37 ns of it).
void BM_ErrorSystemLockstepLanes(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  qc::SimdPath path{};
  if (!select_path(state, path)) return;
  long j = 0;
  for (auto _ : state) {
    qc::ErrorSystemRun runs[qc::kErrorSystemLanes];
    qc::ErrorSystemStats out[qc::kErrorSystemLanes];
    for (int i = 0; i < qc::kErrorSystemLanes; ++i)
      runs[i] = qc::error_system_run(s, o, 0, j++ % 256);
    qc::run_error_system_block(runs, qc::V1Candidate{runs[0].gains}, out, nullptr, 100, path);
    benchmark::DoNotOptimize(out);
  }
  state.counters["trajectories_per_s"] = benchmark::Counter(
      double(state.iterations()) * qc::kErrorSystemLanes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ErrorSystemLockstepLanes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// 10,000 idealised x error-system trajectories on all cores, on SSE2 (argument 0) and AVX2
/// (argument 1) (issue 15's target: under 3 s on this machine's two cores; about 5 s on SSE2,
/// 9.6-15 s before the SIMD rewrite).
void BM_TenThousandErrorSystemTrajectoriesAllCores(benchmark::State& state) {
  const qc::Scenario s{};
  qc::LyapunovCheckOptions o;
  o.samples = 10000;
  qc::SimdPath path{};
  if (!select_path(state, path)) return;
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
          qc::run_error_system_block(runs, qc::V1Candidate{runs[0].gains}, &out[std::size_t(j)],
                                     nullptr, 100, path);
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
    ->Arg(0)
    ->Arg(1)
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
