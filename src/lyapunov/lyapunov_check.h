// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// `quadcert lyapunov-check`: Theorems 1 and 2 and the ESO condition of the paper evaluated
/// along sampled trajectories (subsystems.h) of three kinds: the idealised error system
/// (7)-(9), the idealised ADRC inner loop (14)-(20) with a bounded ω, and the full closed loop
/// of the simulator (ADRC or PID, with the scenario's disturbances).
///
/// Trajectory indices (what --replay takes) are global and do not depend on --trajectory:
///   [0, 3N)        error system, axis x, y, z (N = samples per axis)
///   [3N, 6N)       inner loop, axis roll, pitch, yaw
///   [6N, 6N + C)   full closed loop (C = closed_loop_samples; index 6N is the scenario's own
///                  initial state and disturbance seed, the others are perturbed)
///
/// Verdicts: "holds", "holds-approximately" (with a margin: only where the claim is expected
/// to hold approximately, i.e. the full closed loop and the assumptions), "violated" (with the
/// worst counterexample). Results are independent of the thread count: every trajectory is a
/// pure function of (options, scenario, index), and reductions run in index order.

#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lyapunov/sampling.h"
#include "lyapunov/subsystems.h"
#include "scenario/scenario.h"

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
/// The ultimate bound asked of (23) on |ζ| [rad/s]: 0.05 rad/s ≈ 3 deg/s, a rate-tracking error
/// a flight controller would call small ("arbitrarily small ζ0" in the theorem).
inline constexpr double kDefaultZeta0 = 0.05;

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
  double inner_settle_s = 0.5;   ///< M1 and ESO errors after this (ideal inner loop) [s]
  double closed_settle_s = 1.0;  ///< the same in the closed loop [s]
  int omega_components = 3;      ///< sinusoids in ω(t)
  int threads = 0;               ///< 0: std::thread::hardware_concurrency()
  long heat_map_stride = 200;    ///< every n-th sample of the x error system kept for the map
  LyapunovBoxes boxes{};
  /// Optional: called (serialised) with (trajectory jobs done, jobs) after each job.
  std::function<void(long, long)> progress{};
  /// Throws InvalidInput naming the option and value.
  void validate() const;
};

struct Counterexample {
  std::optional<long> trajectory;  ///< none for a claim about gains
  double t_s = kNaN;
  std::vector<std::pair<std::string, double>> state;
  double value = kNaN;
  std::string replay;  ///< command line that reruns the trajectory (set by the CLI)
};

struct ClaimEntry {
  std::string id, system, axis, kind = "claim", statement, verdict, note;
  double margin = kNaN;  ///< for holds-approximately
  long trajectories = 0, samples = 0;
  nlohmann::json values = nlohmann::json::object();
  std::optional<Counterexample> counterexample;  ///< the worst (always for a violation)
  long plot_trajectory = -1;                     ///< trajectory worth plotting (worst), -1: none
};

struct LyapunovCheckResult {
  std::vector<ClaimEntry> claims;
  std::vector<std::array<double, 3>> heat_points;  ///< (x̃1, x̃2, V1') of the x error system
  long trajectories = 0;
  double wall_time_s = 0.0;
  int threads = 1;
  bool any_violated() const;
  nlohmann::json to_json() const;
};

/// Runs the check. Throws InvalidInput for bad options, qc::Interrupted (core/interrupt.h) when
/// a signal arrives (polled before each trajectory job).
LyapunovCheckResult run_lyapunov_check(const Scenario& scenario,
                                       const LyapunovCheckOptions& options);

/// Where a global trajectory index points.
struct TrajectoryRef {
  enum Kind { kErrorSystem, kInnerLoop, kClosedLoop } kind;
  int axis;  ///< 0..2 (unused for the closed loop)
  long j;    ///< index within its kind and axis
};
/// Throws InvalidInput if the index is out of range for the options.
TrajectoryRef locate_trajectory(const LyapunovCheckOptions& options, long index);
long total_trajectories(const LyapunovCheckOptions& options);

/// The sampled set-ups of one trajectory (exposed for replay and tests).
ErrorSystemRun error_system_run(const Scenario& s, const LyapunovCheckOptions& o, int axis, long j);
InnerLoopRun inner_loop_run(const Scenario& s, const LyapunovCheckOptions& o, int axis, long j);
Scenario closed_loop_scenario(const Scenario& s, const LyapunovCheckOptions& o, long j);

/// Reruns one trajectory and returns its time series as CSV text (header + one row a sample).
std::string replay_trajectory_csv(const Scenario& scenario, const LyapunovCheckOptions& options,
                                  long index);

/// Relative tolerance of the agreement between the closed form of V1' and the central
/// difference of V1 along an RK4 trajectory with step h (see lyapunov_check.cc).
double v1_agreement_tolerance(const PositionAxisGains& g, double step_s);

}  // namespace qc
