// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The options of `quadcert lyapunov-check` (lyapunov_check.h) and their policies: the sampling
/// boxes and their `NAME=LO,HI` specification, the trajectory selection, the default radii and
/// tolerances with their reasons, the settle times that follow a common horizon, and the
/// command line that replays one trajectory.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "quadcert/lyapunov/sampling.h"
#include "quadcert/lyapunov/subsystems.h"

namespace qc {

/// Boxes from which initial states and disturbance parameters are drawn.
struct LyapunovBoxes {
  SampleRange error_e1{-2.0, 2.0};                ///< x̃1(0) [m]
  SampleRange error_e2{-2.0, 2.0};                ///< x̃2(0) [m/s]
  SampleRange inner_x1{-1.0, 1.0};                ///< x1(0) [rad/s]
  SampleRange inner_f0{-20.0, 20.0};              ///< f(0) [rad/s²]
  SampleRange inner_omega_amplitude{0.0, 100.0};  ///< A_j of each ω component [rad/s³]
  SampleRange inner_omega_frequency{0.1, 5.0};    ///< F_j [Hz]
  SampleRange inner_v_amplitude{0.0, 1.0};        ///< rate reference amplitude [rad/s]
  SampleRange inner_v_frequency{0.1, 2.0};        ///< rate reference frequency [Hz]
  SampleRange inner_b_scale{1.0, 1.0};            ///< b_true = b0·scale (1: the exact b0 of Thm 2)
  SampleRange closed_position{-0.5, 0.5};         ///< offset of the initial position [m]
  SampleRange closed_velocity{-0.5, 0.5};         ///< offset of the initial velocity [m/s]
  SampleRange closed_angle{-0.1, 0.1};            ///< offset of the initial angles [rad]
  SampleRange closed_rate{-0.5, 0.5};             ///< offset of the initial rates [rad/s]
  void validate() const;
  /// Sets one box by its name (the names of validate()'s messages, e.g. "error.e1").
  /// Throws InvalidInput for an unknown name.
  void set(const std::string& name, double lo, double hi);
  static std::vector<std::string> names();
  /// Sets one box from its specification "NAME=LO,HI" (the --box syntax). Throws InvalidInput
  /// naming the specification when it is malformed or LO, HI are not numbers.
  void set_from_spec(const std::string& spec);
  /// "NAME=LO,HI" of every box that differs from the default (shortest round-trip numbers),
  /// in names() order: what --box must say to reproduce these boxes.
  std::vector<std::string> non_default_specs() const;
};

enum class TrajectorySelection { kIdeal, kClosedLoop, kAll };
TrajectorySelection parse_trajectory_selection(const std::string& name);  ///< ideal|closed-loop|all
std::string to_string(TrajectorySelection s);

/// Default tolerances and radii, with their reasons.
/// "Away from the origin" for the idealised error system: max(|x̃1|, |x̃2|) > 1e-6 (m, m/s).
/// At that distance V1' is about -l·(m k)²·1e-12 ≈ -1e-9, still many orders above the
/// rounding of the terms of V1' (1e-16 relative), so a sign is meaningful.
inline constexpr double kDefaultOriginRadius = 1e-6;
/// The full loop tracks to about 1e-2 m (the paper's 0.02 m claim); V1' < 0 is asked outside
/// 0.1 (m, m/s), five times that claim: inside it attitude lag may legitimately make V1' > 0.
inline constexpr double kDefaultClosedLoopRadius = 0.1;
/// Theorem 1's "ideal attitude" is judged by |realised acceleration - τ| against this fraction of
/// the saturation bound S = (m + n)·π/2 of (9): |τ - ẍ^d| < S, so when the deviation stays below
/// S the realised acceleration has the sign of a saturated demand (|a - τ| < |τ| near |τ| = S)
/// and the position law keeps its authority; at or beyond S no sign of a is guaranteed.
inline constexpr double kDefaultIdealAttitudeTolerance = 1.0;
/// The ultimate bound asked of (23) on |ζ| [rad/s]: 0.05 rad/s ≈ 3 deg/s, a rate-tracking error
/// a flight controller would call small ("arbitrarily small ζ0" in the theorem).
inline constexpr double kDefaultZeta0 = 0.05;

/// --worst-case: for each attitude axis a search (falsify/worst_case_omega.h, which the CLI
/// runs: lyapunov does not depend on falsify) finds the ω of the ideal inner loop's own class
/// (omega_components sinusoids, |A_j| <= the amplitude box's upper end, F_j in the frequency
/// box) that maximises M1 and the one that maximises |ζ|/ζ0*; those trajectories join the
/// sampled ones in the Theorem 2 entries, which also report M1 found by search beside M1
/// sampled.
struct WorstCaseOmegaSpec {
  bool enabled = false;
  std::string method = "direct-l";  ///< a `quadcert falsify` method name
  long budget = 200;                ///< simulations per axis and objective (> 0)
};

/// One trajectory found by the worst-case search, with what the search reported.
struct WorstCaseOmegaRun {
  std::string objective;         ///< "m1" or "zeta-peak"
  double search_value = 0.0;     ///< the search's best value of that objective
  std::string optimizer_status;  ///< the method's status words
  long evaluations = 0;          ///< simulations the search ran
  InnerLoopRun run{};            ///< the trajectory (axis, ω, v, index)
};

struct LyapunovCheckOptions {
  long samples = 256;            ///< ideal trajectories per axis and subsystem
  long closed_loop_samples = 4;  ///< full closed-loop runs
  std::uint64_t seed = 1;
  SamplerKind sampler = SamplerKind::kHalton;
  TrajectorySelection selection = TrajectorySelection::kAll;
  double error_horizon_s = 20.0;    ///< error system horizon [s]
  double inner_horizon_s = 5.0;     ///< inner loop horizon [s]
  double closed_horizon_s = 10.0;   ///< closed loop horizon [s] (shortened from the scenario)
  double error_step_s = 0.0;        ///< RK4 step; 0: the scenario's sample period T
  double accel_perturbation = 0.0;  ///< d added to x̃2' of the error system [m/s²]
  double origin_radius = kDefaultOriginRadius;
  double closed_loop_radius = kDefaultClosedLoopRadius;
  double zeta0 = kDefaultZeta0;  ///< [rad/s]
  /// thm1.ideal-attitude: max |a - τ| is compared with this fraction of (m + n)·π/2.
  double ideal_attitude_tolerance = kDefaultIdealAttitudeTolerance;
  double inner_settle_s = 0.5;   ///< M1 and ESO errors after this (ideal inner loop) [s]
  double closed_settle_s = 1.0;  ///< the same in the closed loop [s]
  int omega_components = 3;      ///< sinusoids in ω(t)
  /// thm2.sampled-loop-bound: certify an invariant set of each axis's sampled loop under the
  /// boxes' bounds (|ω| <= omega_components·max A_j, |v'| <= max A_v·2π·max F_v), b = b0.
  bool certify_invariant = true;
  int threads = 0;  ///< 0: std::thread::hardware_concurrency()
  /// Optional: called (serialised) with (trajectory jobs done, jobs) after each job.
  std::function<void(long, long)> progress{};
  long heat_map_stride = 200;  ///< every n-th sample of the x error system kept for the map
  LyapunovBoxes boxes{};
  WorstCaseOmegaSpec worst_case{};
  /// The trajectories of the worst-case search (filled by falsify/worst_case_omega.h when
  /// worst_case.enabled), in axis order; their trajectory indices follow the closed loop's.
  std::vector<WorstCaseOmegaRun> worst_case_runs{};
  /// Throws InvalidInput naming the option and value.
  void validate() const;
  /// One horizon for every kind of trajectory (--horizon) [s]. Settle-time policy: M1 and the
  /// ESO errors are measured after the settle times, which must stay inside the horizon, so
  /// each is capped at half of it. Throws InvalidInput for a non-positive or non-finite horizon.
  void set_horizon(double horizon_s);
};

/// Bounds on the sizes that multiply work and memory (bad input above them). 10,000 idealised
/// x trajectories take 5-7 s on 2 cores (README, Benchmarks), so 10^5 samples (6·10^5
/// trajectories) take about 10 minutes.
inline constexpr long kLyapunovMaxSamples = 100000;
/// One full closed-loop trajectory takes 8-10 ms: 10^4 of them about a minute on 2 cores.
inline constexpr long kLyapunovMaxClosedLoopSamples = 10000;
/// A horizon of 1000 s is 10^6 RK4 steps of 1 ms per trajectory (the defaults: 5-20 s).
inline constexpr double kLyapunovMaxHorizonS = 1000.0;
/// Most RK4 steps of one check in total, (3·samples·(error + inner horizon) + closed·closed
/// horizon) / T: 10^10 steps are about 10 minutes on 2 cores (3·10^7 steps/s, lyapunov_bench).
inline constexpr double kLyapunovMaxTotalSteps = 1e10;

/// The name of each bounded size in the messages of the check_lyapunov_* functions, by key
/// ("samples", "closed_loop_samples", "horizon", "total": the work of samples x horizon): the
/// program's options ("--samples", ...) or the Python module's keywords. A key not in the map
/// is named by itself.
using LyapunovOptionNames = std::map<std::string, std::string>;

/// Throws InvalidInput naming `samples` or `closed_loop_samples` when above
/// kLyapunovMaxSamples or kLyapunovMaxClosedLoopSamples.
void check_lyapunov_sample_counts(long samples, long closed_loop_samples,
                                  const LyapunovOptionNames& names);
/// Throws InvalidInput naming `horizon` when a common horizon is above kLyapunovMaxHorizonS (a
/// NaN passes here and is refused by set_horizon).
void check_lyapunov_horizon(double horizon_s, const LyapunovOptionNames& names);
/// Throws InvalidInput naming `total` when the check would take more than
/// kLyapunovMaxTotalSteps RK4 steps (the step: o.error_step_s, or `sample_period_s` when 0).
void check_lyapunov_total_work(const LyapunovCheckOptions& o, double sample_period_s,
                               const LyapunovOptionNames& names);

/// What a replay command needs beyond the options: how the scenario was named and overridden
/// on the command line, and the output folder.
struct LyapunovInvocation {
  std::string scenario = "paper-sim";  ///< --scenario as given
  std::vector<std::string> sets;       ///< --set KEY=VALUE as given
  std::string out = "out/lyapunov-check";
};

/// The `quadcert lyapunov-check ... --replay INDEX` command that reruns trajectory `index`
/// with the same scenario, boxes, sizes, seed, sampler, horizons and tolerances (shell-quoted).
std::string lyapunov_replay_command(const LyapunovInvocation& inv, const LyapunovCheckOptions& o,
                                    long index);

}  // namespace qc
