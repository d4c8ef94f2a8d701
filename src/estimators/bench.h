// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The estimator benchmark (`quadcert estimator-bench`): every estimator of
/// estimators/estimator.h on every test signal of estimators/test_signals.h, at each sample
/// period, over a sweep of gains and δ1 around Table 2, with and without measurement noise;
/// the small-signal stability of each discrete error map (estimators/discrete_stability.h)
/// checked against simulation; and a closed-loop check of the paper's gains at the paper's two
/// sample periods. One options struct in, one result struct out.
///
/// Gain sweep: a scale κ multiplies the observer bandwidth. For the nonlinear ESO
/// β1 = κ·β1*, β2 = κ²·β2* (β*, Table 2); for the linear ESO ω0 = κ·ω0*. The linear ESO's
/// ω0* is matched to the nonlinear one in one of two ways (Omega0Match):
///   "beta1":        ω0* = β1*/2, so that β1 = 2ω0 equals Table 2's β1;
///   "beta2-linear": ω0* = sqrt(β2*·δ1^(α-1)), so that ω0² equals the nonlinear ESO's
///                   effective gain in the linear region of fal (β2 itself has the units
///                   rad^0.5/s^2.5 for α = 0.5 and cannot be compared with ω0² [1/s²]).
///
/// Noise: one standard-normal sequence n[k] from std::mt19937_64(seed) is scaled by each noise
/// level σ and added to the measurement, y[k] = x1[k] + σ·n[k]: every estimator, gain, signal
/// and level sees the same noise (common random numbers). The seed is reported.
///
/// Determinism: cases run on `threads` threads of qc::parallel_for (core/parallel.h), each
/// result stored at its case's index, so results do not depend on the thread count or
/// scheduling. A signal stops the hand-out of cases (qc::Interrupted, core/interrupt.h).

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadcert/control/eso.h"
#include "quadcert/core/judgement.h"
#include "quadcert/estimators/discrete_stability.h"
#include "quadcert/estimators/estimator.h"
#include "quadcert/estimators/metrics.h"
#include "quadcert/estimators/test_signals.h"

namespace qc {

enum class Omega0Match { kBeta1, kBeta2Linear };
Omega0Match parse_omega0_match(const std::string& name, const std::string& key = "omega0_match");
std::string to_string(Omega0Match match);

/// ω0* of the linear ESO matched to nonlinear gains `g` (see the file comment). [rad/s]
double matched_omega0(const EsoGains& g, Omega0Match match);

/// Longest synthetic or recorded signal [s]: the traces keep t, f and z2 of every
/// (estimator, signal, T), 84 series in the default configuration, 100 MB at 60 s and 1 ms.
inline constexpr double kMaxBenchDurationS = 60.0;
/// Longest closed-loop check [s] (three simulator runs at about 2000x real time).
inline constexpr double kMaxBenchClosedLoopS = 3600.0;
/// Most points per axis of the convergence map (200 x 200 x 12 runs of duration_s).
inline constexpr int kMaxBenchMapPoints = 200;
/// Most estimator updates of one benchmark: 1e10 at about 12 ns each is two minutes on one core
/// (README, Benchmarks); the default configuration needs 4.1e7.
inline constexpr double kMaxBenchEstimatorSteps = 1e10;

struct EstimatorBenchOptions {
  // Run
  double duration_s = 1.0;                             ///< synthetic signals [s]
  std::vector<double> sample_periods_s{0.001, 0.002};  ///< §5.1 and §5.2 [s]
  std::uint64_t seed = 20190101;                       ///< measurement-noise seed
  int threads = 2;
  std::vector<EstimatorKind> estimators{EstimatorKind::kNonlinearEuler,
                                        EstimatorKind::kNonlinearHeun, EstimatorKind::kLinearEuler,
                                        EstimatorKind::kLinearZoh};
  std::vector<Omega0Match> omega0_matches{Omega0Match::kBeta1, Omega0Match::kBeta2Linear};
  DriveMode drive = DriveMode::kCancel;
  // Gains
  EsoGains nominal{};  ///< Table 2 roll (β1 = 1400, β2 = 2.9e4, b0 = 500) and δ1 = 0.01
  std::vector<double> gain_scales{0.25, 0.5, 0.7, 1.0, 1.4, 2.0};    ///< κ
  std::vector<double> delta1_values{0.001, 0.003, 0.01, 0.03, 0.1};  ///< δ1 [rad/s]
  // Convergence map (step signal, no noise) over a finer geometric grid
  std::array<double, 2> map_gain_range{0.2, 3.0};
  std::array<double, 2> map_delta1_range{0.0005, 0.2};
  std::array<int, 2> map_points{17, 13};  ///< gain points, δ1 points
  // Signals
  double amplitude = 10.0;   ///< step, sine, chirp [rad/s²] (a 0.02 N·m torque on Ix = 2e-3)
  double ramp_slope = 10.0;  ///< [rad/s³]
  std::vector<double> sine_frequencies_hz{2.0, 10.0, 50.0};
  double chirp_start_hz = 0.5;
  double chirp_end_hz = 50.0;
  bool recorded = true;              ///< the f of a closed-loop run of qc::paper_sim_setup()
  int recorded_axis = 0;             ///< 0 roll, 1 pitch, 2 yaw
  double recorded_duration_s = 4.0;  ///< [s]
  std::vector<double> noise_std{0.0, 0.002, 0.02};  ///< measurement noise σ [rad/s]
  double closed_loop_duration_s = 10.0;             ///< closed-loop checks of the paper's gains [s]
  MetricOptions metrics{};
  std::function<void(double)> progress{};  ///< optional, fraction done

  /// Throws InvalidInput naming the config key (non-positive T or gain, empty sweep, a size
  /// above the kMaxBench* bounds, ...).
  void validate() const;
  /// Estimator updates the benchmark runs (every case x the longest signal / the shortest T).
  double total_estimator_steps() const;
};

/// The --quick reductions of `base` (a smoke test of a few seconds): 0.3 s runs, κ in
/// {0.5, 1, 2}, δ1 in {0.003, 0.01}, one sine (10 Hz), noise {0, 0.02}, 1 s recording,
/// 5 x 4 map, 3 s closed-loop checks.
EstimatorBenchOptions quick_options(EstimatorBenchOptions base);

/// One estimator as compared: kind, and for a linear kind the ω0 matching.
struct EstimatorVariant {
  EstimatorKind kind = EstimatorKind::kNonlinearEuler;
  Omega0Match match = Omega0Match::kBeta1;  ///< linear kinds only
  std::string label;                        ///< "nleso-euler", "leso-zoh@beta1", ...
};

/// Estimator options of `v` at gain scale κ and δ1 around nominal gains `g`.
EstimatorOptions variant_options(const EstimatorVariant& v, const EsoGains& g, double scale,
                                 double delta1, double sample_period_s);

struct BenchRecord {
  int variant = 0, signal = 0, period = 0;  ///< indices into the result's lists
  double gain_scale = 1.0, delta1 = 0.01, noise_std = 0.0;
  double beta1 = 0.0, beta2 = 0.0;  ///< gains used (linear: 2ω0, ω0²)
  double omega0 = EstimateMetrics::kNull;
  double spectral_radius = EstimateMetrics::kNull;  ///< of the linearised error map
  EstimateMetrics metrics{};
};

/// z2 against f at the default gains, without noise (for the plots).
struct Trace {
  int variant = 0, signal = 0, period = 0;
  std::vector<double> t, f, z2;
};

/// Small-signal prediction against simulation, per Table 2 axis, T and estimator.
struct StabilityRow {
  std::string axis;
  double sample_period_s = 0.0;
  int variant = 0;
  EstimatorOptions options{};
  DiscreteStability stability{};
  bool simulated_diverged = false;   ///< on the step signal without noise
  bool simulated_converged = false;  ///< into the absolute band
  double simulated_final_abs_error = 0.0;
  bool agrees = false;  ///< predicted stable == not diverged
};

struct ConvergenceMap {
  int variant = 0, period = 0;
  std::vector<double> gain_scales, delta1_values;
  /// [δ1 index][gain index]: 0 diverged, 1 bounded but not converged, 2 converged.
  std::vector<std::vector<int>> status;
  std::vector<std::vector<double>> spectral_radius;
};

struct ClosedLoopCheck {
  std::string scenario;
  double sample_period_s = 0.0;
  double duration_s = 0.0;
  bool diverged = false;
  double diverged_at_s = EstimateMetrics::kNull;
  std::string reason;
  double max_abs_z2_minus_f = 0.0;  ///< over the run, the recorded axis [rad/s²]
};

struct ReplayCheck {
  std::string axis;
  long samples = 0;
  double max_abs_z2_difference = 0.0;  ///< wrapper fed the recorded (y, u) vs simulator's z2
  bool bit_identical = false;
};

struct EstimatorBenchResult {
  EstimatorBenchOptions options;
  std::vector<EstimatorVariant> variants;
  std::vector<SignalSpec> signals;
  std::vector<BenchRecord> records;
  std::vector<Trace> traces;
  std::vector<StabilityRow> stability;
  std::vector<ConvergenceMap> maps;
  std::vector<ClosedLoopCheck> closed_loop;
  ReplayCheck replay;
  std::vector<std::string> findings;  ///< sentences with numbers
  /// The paper's ESO (nleso-euler) with Table 2 gains is predicted stable and does not
  /// diverge at every configured sample period; false is a finding (exit status 1).
  bool paper_eso_stable_at_all_periods = false;
  /// The same verdict with what backs it: value = the largest spectral radius of the
  /// linear-region error map of the paper's ESO over the axes and sample periods, threshold 1;
  /// violated when a period is predicted unstable or its simulation diverges (the
  /// counterexample names the worst axis and period), not-judged when a map is undefined.
  Judgement paper_eso_stability;
  double wall_time_s = 0.0;
};

EstimatorBenchResult run_estimator_bench(const EstimatorBenchOptions& options);

}  // namespace qc
