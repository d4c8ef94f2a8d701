// SPDX-License-Identifier: MIT
/// @file
/// Nanoseconds per full controller step of qc::FlightController (position laws (9), (10) and
/// the z law, target angles (11), (12), three attitude loops (24) + ADRC (16)-(17), (20), or
/// the PID baseline), Table 2 gains, T = 1 ms. Measurements and references vary over a
/// 1024-sample loop along the §5.1 circle with small perturbations and noise.
/// Run: ./build-estimators/controller_step_bench --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "quadcert/control/flight_controller.h"
#include "quadcert/sim/reference.h"

namespace {

constexpr std::size_t kSamples = 1024;  // power of two: index by mask
constexpr double kT = 0.001;            // §5.1 sample period [s]

struct Samples {
  std::vector<qc::FlightMeasurement> m;
  std::vector<qc::FlightReference> r;
  Samples() : m(kSamples), r(kSamples) {
    qc::ReferenceGenerator ref(qc::ReferenceParams{});
    std::mt19937_64 rng(2);
    std::normal_distribution<double> pos(0.0, 0.02);
    std::normal_distribution<double> ang(0.0, 0.02);
    for (std::size_t k = 0; k < kSamples; ++k) {
      const double t = 3.0 + kT * static_cast<double>(k);
      r[k] = ref.at(t);
      for (int i = 0; i < 3; ++i) {
        m[k].position_m[i] = r[k].position_m[i] + pos(rng);
        m[k].velocity_m_s[i] = r[k].velocity_m_s[i] + pos(rng);
        m[k].angle_rad[i] = ang(rng);
        m[k].rate_rad_s[i] = 5.0 * ang(rng);
      }
    }
  }
};

const Samples& samples() {
  static const Samples s;
  return s;
}

void run(benchmark::State& state, qc::FlightController& c) {
  const auto& s = samples();
  std::size_t k = 0;
  for (auto _ : state) {
    qc::FlightCommand cmd = c.step(s.m[k], s.r[k]);
    k = (k + 1) & (kSamples - 1);
    benchmark::DoNotOptimize(cmd);
  }
}

void BM_FlightControllerStepAdrc(benchmark::State& state) {
  qc::FlightController c(qc::FlightControllerParams{},
                         qc::make_adrc_attitude(qc::table2_adrc_params(), kT));
  run(state, c);
}
BENCHMARK(BM_FlightControllerStepAdrc);

void BM_FlightControllerStepPid(benchmark::State& state) {
  qc::FlightController c(qc::FlightControllerParams{},
                         qc::make_pid_attitude(qc::default_pid_params(), kT));
  run(state, c);
}
BENCHMARK(BM_FlightControllerStepPid);

}  // namespace

BENCHMARK_MAIN();
