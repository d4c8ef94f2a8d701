// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A worst-case problem of `quadcert falsify`: (system, objective, disturbance class). The
/// objective is a function of the class's parameter vector p, maximised by the search
/// (falsify/search.h); every evaluation is one simulation with the project's own code:
///  - error-system (axis x, y, z): (7)-(9) with additive acceleration disturbance d(t)
///    (loops/error_system.h over qc::position_error_accel_perturbed of control/error_systems.h,
///    Odeint RK4 at a fixed step);
///  - inner-loop (axis roll, pitch, yaw): the real qc::AdrcAxisController::step_rate at T on the
///    plant (14) x1' = f + b·u with f' = ω(t) = d(t), (14) integrated exactly over each held
///    interval (the class gives ∫f exactly), analysed by qc::analyse_inner_series (the same
///    Theorem 2 quantities as lyapunov-check);
///  - closed-loop (no axis): qc::simulate on a scenario with the class added on force/torque
///    channels and scenario parameters as search variables (falsify/closed_loop.h); objective
///    spec, -robustness of a threshold specification on a summary metric.
/// A value above the objective's claim threshold is a counterexample to that claim.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/control/position_law.h"
#include "quadcert/falsify/closed_loop.h"
#include "quadcert/falsify/disturbance_class.h"
#include "quadcert/loops/inner_loop.h"

namespace qc {

enum class FalsifySystem { kErrorSystem, kInnerLoop, kClosedLoop };
enum class FalsifyObjective {
  kPeakPositionError,
  kV1dot,
  kPeakEsoError,
  kM1,
  kV3dot,
  kZetaPeak,
  kSpec
};

const char* to_string(FalsifySystem s);     ///< "error-system", "inner-loop", "closed-loop"
const char* to_string(FalsifyObjective o);  ///< "peak-position-error", "v1dot", ...
FalsifySystem parse_falsify_system(const std::string& word);        ///< throws InvalidInput
FalsifyObjective parse_falsify_objective(const std::string& word);  ///< throws InvalidInput
/// "x", "y", "z" for the error system, "roll", "pitch", "yaw" for the inner loop -> 0, 1, 2
/// (closed-loop has no axis: only its default "all" -> 0).
/// Throws InvalidInput naming the allowed axes of `system`.
int parse_falsify_axis(FalsifySystem system, const std::string& word);
const char* falsify_axis_name(FalsifySystem system, int axis);

/// Most samples of one evaluation (error-system horizon_s / step_s, inner-loop horizon_s / T):
/// response.csv keeps one row per sample (about 60 MB of CSV at 10^6), and one evaluation of
/// 10^6 RK4 steps takes about 0.3 s.
inline constexpr double kMaxFalsifySamples = 1e6;
/// Most entries of the parameter vector (closed-loop: every channel's class block and the
/// search variables): NLopt's populations hold 10-20 (n + 1) points of n entries, and random
/// keeps every sample.
inline constexpr int kMaxFalsifyParameters = 10000;

/// The error system's set-up (defaults: Table 1 x gains, from rest, 20 s).
struct ErrorSystemSetup {
  PositionAxisGains gains{};
  double step_s = 0.01;     ///< RK4 step h [s]
  double horizon_s = 20.0;  ///< [s]
  double start_s = 0.0;     ///< peak-position-error counts samples at t >= start_s [s]
  double e1_0 = 0.0;        ///< x̃1(0) [m]
  double e2_0 = 0.0;        ///< x̃2(0) [m/s]
  double radius = 0.05;     ///< v1dot counts samples with max(|x̃1|, |x̃2|) >= radius
};

/// The inner loop's set-up (defaults: Table 2 roll gains, T = 1 ms, b = b0, v = 0).
struct InnerLoopSetup {
  AdrcAxisParams params{};
  double b_true = 500.0;          ///< plant gain 1/I [1/(kg·m²)]
  double sample_period_s = 1e-3;  ///< T [s]
  double horizon_s = 2.0;         ///< [s]
  double settle_s = 0.5;          ///< the objectives count samples at t >= settle_s [s]
  double f0 = 0.0;                ///< f(0) [rad/s²]
  double v_amplitude = 0.0;       ///< v(t) = A_v sin(2π F_v t) [rad/s]
  double v_frequency_hz = 1.0;
  double zeta0 = 0.05;          ///< the ζ0 asked of (23) [rad/s]
  int eso_error_component = 1;  ///< peak-eso-error: 1 for |e1|, 2 for |e2|
};

/// The sampled inner loop's options of a set-up (loops/inner_loop.h): its gains, b, T and
/// v(t) = A_v sin(2π F_v t).
InnerLoopOptions inner_loop_options(const InnerLoopSetup& s);

/// A problem. `threshold` is the claim's bound (value > threshold: counterexample); NaN means
/// the objective's default (v1dot, v3dot: 0; m1: α1·fal(ζ0), i.e. (23) with the configured α1
/// and ζ0; the others: no claim, +infinity).
struct FalsifyProblem {
  FalsifySystem system = FalsifySystem::kErrorSystem;
  int axis = 0;
  FalsifyObjective objective = FalsifyObjective::kPeakPositionError;
  DisturbanceClass disturbance{};
  ErrorSystemSetup error{};
  InnerLoopSetup inner{};
  ClosedLoopFalsifySetup closed{};
  double threshold = std::numeric_limits<double>::quiet_NaN();

  /// Throws InvalidInput when the objective does not fit the system, a set-up value is out of
  /// range, or the class's bounds are bad. Also sets disturbance.horizon_s to the system's.
  void validate();
  /// The claim's bound (default resolved).
  double claim_threshold() const;
  /// The claim a value above claim_threshold() defeats, in words.
  std::string claim() const;
  /// The box of the parameter vector (the class's, or for closed-loop one class block per
  /// channel and the search variables) and its names.
  std::vector<double> lower() const;
  std::vector<double> upper() const;
  std::vector<std::string> parameter_names() const;
};

/// One evaluation: the objective's value and what it is made of.
struct Evaluation {
  double value = 0.0;        ///< the objective (maximised) [objective's unit]
  bool finite = true;        ///< every sample finite (else value is -infinity)
  double peak_time_s = 0.0;  ///< where the value was attained
  /// False when no sample fell in the claim's domain (v1dot: none at the radius; v3dot: none
  /// outside ζ0*; zeta-peak: ζ0* = 0): `value` is then the lowest double, not a value.
  bool in_domain = true;
  /// Objective-specific extras (m1: alpha1_min_23, zeta0_star; v3dot: samples_outside, ...).
  std::vector<std::pair<std::string, double>> extras;
};

/// Evaluates the problem at parameter vector `p` (one simulation). Deterministic.
Evaluation evaluate(const FalsifyProblem& problem, const std::vector<double>& p);

/// One row of the response to a disturbance: t, d(t), and the system's two states (x̃1, x̃2
/// for the error system; ζ and the ESO error e1 or e2 for the inner loop; for closed-loop, d
/// is the first selected channel (0 if none), y1 the position error [m], y2 the tilt [deg],
/// at the scenario's logged samples).
struct ResponseRow {
  double t_s, d, y1, y2;
};
/// Names of the two response columns of `system`.
std::array<const char*, 2> response_columns(const FalsifyProblem& problem);
/// The response time series at `p` (the same simulation as evaluate()).
std::vector<ResponseRow> response(const FalsifyProblem& problem, const std::vector<double>& p);

}  // namespace qc
