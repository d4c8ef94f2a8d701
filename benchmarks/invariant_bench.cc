// SPDX-License-Identifier: MIT
/// @file
/// The certified invariant set of the sampled attitude inner loop (invariant/): the Table 2
/// roll point at T = 1 ms under |ω| <= W, with v constant (the falsify inner-loop default) and
/// with |v'| <= 4π rad/s² (lyapunov-check's reference box); the target is under 1 s
/// for the point.

#include <benchmark/benchmark.h>

#include "quadcert/invariant/inner_loop_invariant.h"

namespace {

void BM_InvariantTable2Roll(benchmark::State& state) {
  qc::InnerLoopInvariantOptions o;
  o.params = qc::table2_adrc_params()[0];
  o.b_true = o.params.eso.b0;
  o.omega_bound = double(state.range(0));
  o.v_dot_bound = state.range(1) == 0 ? 0.0 : 4.0 * qc::kPi;
  long cells = 0;
  for (auto _ : state) {
    const qc::InnerLoopInvariantResult r = qc::certify_inner_loop_invariant(o);
    if (r.verdict != qc::Verdict::kCertified) state.SkipWithError("not certified");
    cells = r.cells;
    benchmark::DoNotOptimize(r);
  }
  state.counters["cells"] = double(cells);
}
BENCHMARK(BM_InvariantTable2Roll)
    ->Args({100, 0})
    ->Args({300, 0})
    ->Args({300, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
