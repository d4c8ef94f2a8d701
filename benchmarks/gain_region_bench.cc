// SPDX-License-Identifier: MIT
/// @file
/// Boxes decided per second by the gain-region branch and bound, per condition (counter
/// "boxes/s"; performance: simulated cells), on one thread and on two (v1-decrease: threads and
/// resolution); and the 256 × 256
/// slice of the ESO gain plane (the eso-gains preset: a 1/256 map grid with boundary boxes split to
/// 1/1024; and, for comparison, splitting stopped at the pixel, 1/256 and 1/512) with its undecided
/// fraction (counter "undecided_%").

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "quadcert/certify/gain_region.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace {

/// Runs `o` on state.range(0) threads; counters "boxes/s" and "undecided_%" (first condition).
void run_options(benchmark::State& state, qc::GainRegionOptions o) {
  o.threads = int(state.range(0));
  long boxes = 0;
  double undecided = 0.0;
  for (auto _ : state) {
    const qc::GainRegionResult r = qc::run_gain_region(o);
    boxes += r.regions[0].boxes_evaluated;
    undecided = r.regions[0].undecided_fraction;
    benchmark::DoNotOptimize(r);
  }
  state.counters["boxes/s"] = benchmark::Counter(double(boxes), benchmark::Counter::kIsRate);
  state.counters["undecided_%"] = 100.0 * undecided;
}

/// `min_width` empty: the preset's own smallest width; otherwise the smallest split width
/// (a TOML number, written exactly).
void run_preset(benchmark::State& state, const std::string& preset, const std::string& condition,
                int resolution, const std::string& min_width = "") {
  std::vector<std::string> sets = {"conditions=[\"" + condition + "\"]",
                                   "resolution=" + std::to_string(resolution)};
  if (!min_width.empty()) sets.push_back("min_relative_width=" + min_width);
  run_options(state, qc::gain_region_preset(preset, sets));
}

/// The 256 × 256 slice as the preset decides it (boundary split to 1/1024).
void BM_EsoLinearDiscrete256(benchmark::State& s) {
  run_preset(s, "eso-gains", "eso-linear-discrete", 256);
}
/// Splitting stopped at the pixel (1/256, 1/512): the undecided band is one cell wide.
void BM_EsoLinearDiscrete256PixelOnly(benchmark::State& s) {
  run_preset(s, "eso-gains", "eso-linear-discrete", 256, "0.00390625");
}
void BM_EsoLinearDiscrete512PixelOnly(benchmark::State& s) {
  run_preset(s, "eso-gains", "eso-linear-discrete", 512, "0.001953125");
}
void BM_EsoDeltaT256(benchmark::State& s) {
  run_preset(s, "eso-delta-T", "eso-linear-discrete", 256);
}
void BM_EsoCondition256(benchmark::State& s) { run_preset(s, "eso-gains", "eso-condition", 256); }
void BM_Theorem223(benchmark::State& s) { run_preset(s, "alpha1-m1", "theorem2-23", 256); }
void BM_EsoDiscreteRoa(benchmark::State& s) { run_preset(s, "eso-roa", "eso-discrete-roa", 256); }
void BM_PositionSaturation(benchmark::State& s) {
  run_preset(s, "position-gains", "position-saturation", 256);
}
/// performance: each box is a simulation of paper-sim (6 s) at its centre, 4 x 4 samples.
void BM_Performance(benchmark::State& s) {
  run_options(s, qc::parse_gain_region_config(R"(scenario = "paper-sim"
scenario_set = ["scenario.duration_s=6"]
conditions = ["performance"]
[parameters]
"position.x.k" = [1.0, 17.0]
"position.x.l" = [1.0, 9.0]
[performance]
metric = "max_xy_axis_error_after_3s_m"
bound = 0.02
samples_per_axis = 4
max_simulations = 16
)",
                                              "performance-x-kl", {}));
}
/// v1-decrease on its preset (each box is a best-first search over the states, cut in r at its
/// two thresholds): threads and resolution; 256 is the preset itself.
void BM_V1Decrease(benchmark::State& s) {
  run_preset(s, "v1-ultimate-bound", "v1-decrease", int(s.range(1)));
}

BENCHMARK(BM_EsoLinearDiscrete256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EsoLinearDiscrete256PixelOnly)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EsoLinearDiscrete512PixelOnly)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EsoDeltaT256)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EsoCondition256)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Theorem223)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EsoDiscreteRoa)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PositionSaturation)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Performance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_V1Decrease)
    ->Args({1, 64})
    ->Args({2, 64})
    ->Args({2, 256})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
