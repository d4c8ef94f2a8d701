// SPDX-License-Identifier: MIT
/// @file
/// quadcert reach on the ARCH-COMP QUAD benchmark (reach/arch_quad.h), one core: one validated
/// flowpipe of the whole box over 5 s (500 steps of 0.01 s, order 4), and the whole decision
/// of a Δ (the 1065 simulations, the flowpipe, and for Δ = 0.8 the witnesses' flowpipes). The
/// issue's target: Δ = 0.1 and 0.4 decided in under 10 s each on one core.

#include <benchmark/benchmark.h>

#include "quadcert/reach/arch_quad.h"
#include "quadcert/reach/sampled_loop.h"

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

/// The paper's sampled loop (reach/sampled_loop.h) from paper-sim's start, the initial box
/// `range(0)`/10000 times the (±0.05 m, ±0.05 m/s, ±1°, ±0.05 rad/s) with |F| at the
/// same share of 0.1 N, towards a horizon of 2 s: how far the enclosure gets (samples, the
/// reason it stopped) and the roll rate's and ζ_roll's bands at the last sample.
void BM_SampledLoopReach(benchmark::State& state) {
  qc::SampledLoopReachOptions o;
  const double scale = double(state.range(0)) / 1e4;
  for (int i = 0; i < 3; ++i) {
    o.position_half_width_m[i] *= scale;
    o.velocity_half_width_m_s[i] *= scale;
    o.angle_half_width_rad[i] *= scale;
    o.rate_half_width_rad_s[i] *= scale;
    o.force_bound_N[i] *= scale;
  }
  o.max_generators = int(state.range(1));
  qc::SampledLoopReach r;
  for (auto _ : state) {
    r = qc::reach_sampled_loop(o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["samples"] = double(r.samples.size());
  state.counters["complete"] = r.complete ? 1.0 : 0.0;
  if (!r.samples.empty()) {
    state.counters["roll_rate_band"] = r.samples.back().state[qc::kPhiDot].width();
    state.counters["zeta_roll_band"] = r.samples.back().outputs[qc::kLoopZetaRoll].width();
    state.counters["x_band"] = r.samples.back().state[qc::kX].width();
  }
  if (!r.complete) state.SetLabel(r.stopped_because);
}
BENCHMARK(BM_SampledLoopReach)
    ->Args({1, 200})
    ->Args({10, 200})
    ->Args({10, 600})
    ->Args({100, 200})
    ->Args({10000, 200})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
