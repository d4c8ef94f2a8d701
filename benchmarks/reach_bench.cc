// SPDX-License-Identifier: MIT
/// @file
/// quadcert reach on the ARCH-COMP QUAD benchmark (reach/arch_quad.h), one core: one validated
/// flowpipe of the whole box over 5 s (500 steps of 0.01 s, order 4), and the whole decision
/// of a Δ (the 1065 simulations, the flowpipe, and for Δ = 0.8 the witnesses' flowpipes). The
/// issue's target: Δ = 0.1 and 0.4 decided in under 10 s each on one core.

#include <benchmark/benchmark.h>

#include "quadcert/reach/arch_quad.h"

namespace {

double delta_of(const benchmark::State& state) { return double(state.range(0)) / 10.0; }

void BM_ArchQuadFlowpipe(benchmark::State& state) {
  std::array<qc::Interval, 12> box;
  for (int i = 0; i < 12; ++i) {
    box[i] = i < 6 ? qc::Interval(-delta_of(state), delta_of(state)) : qc::Interval(0.0);
  }
  const qc::ArchQuadField f{};
  const qc::FlowpipeOptions o;
  for (auto _ : state) {
    const auto fp = qc::compute_flowpipe<12, 4>(f, qc::Zonotope<12>::of_box(box), o);
    if (!fp.complete) state.SkipWithError("flowpipe incomplete");
    benchmark::DoNotOptimize(fp);
  }
}
BENCHMARK(BM_ArchQuadFlowpipe)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_ArchQuadDecide(benchmark::State& state) {
  qc::ArchQuadReachOptions o;
  o.delta = delta_of(state);
  o.threads = 1;
  for (auto _ : state) {
    const qc::ArchQuadReachResult r = qc::reach_arch_quad(o);
    if (r.verdict == qc::Verdict::kUndecided) state.SkipWithError("undecided");
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ArchQuadDecide)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
