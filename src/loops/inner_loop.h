// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The sampled-data inner loop of one attitude axis, written once as a stepper templated on the
/// scalar: lyapunov/ (Theorem 2 along sampled trajectories), falsify/ (the double objective,
/// and the Ipopt transcription on an AD scalar) and any set-valued analysis (intervals) drive
/// this one loop.
///
/// At sample k (t_k = k·T):
///   v[k], v'[k]     the rate reference (a sinusoid, qc::SineRateReference) and its derivative
///   u[k]            (20) from the ESO state z[k] (qc::AdrcAxisControllerOf::step_rate), then
///   z[k+1]          the forward-Euler ESO update (16)-(17) with the measured x1[k] and u[k]
///   x1[k+1]         the plant (14) over [t_k, t_k+1] with u held: x1 + ∫f + b·u·T (exact)
/// where b is the plant's true gain 1/I (Theorem 2 assumes b = b0) and f the total disturbance,
/// whose value f[k] and integral ∫_{t_k}^{t_k+1} f the caller's disturbance supplies (a bounded
/// ω = f' of a class, a sum of sinusoids, a piece of a shooting transcription...).
///
/// The observables of a sample (qc::inner_loop_observables): ζ = v - z1, the ESO errors
/// e1 = z1 - x1 and e2 = z2 - f, the drive term v' + β1·e1 that (23) bounds by M1, V3 = ½ζ² and
/// the proof's closed form of V3' (loops/inner_loop_lyapunov.h).

#include <array>
#include <cmath>

#include "quadcert/control/attitude.h"
#include "quadcert/control/error_systems.h"
#include "quadcert/core/scalar.h"
#include "quadcert/loops/inner_loop_lyapunov.h"

namespace qc {

/// v(t) = A·sin(2πF·t + φ) [rad/s] and v'(t) = A·2πF·cos(2πF·t + φ) [rad/s²].
struct SineRateReference {
  double amplitude_rad_s = 1.0;  ///< A
  double frequency_hz = 1.0;     ///< F
  double phase_rad = 0.0;        ///< φ
  double v(double t) const {
    return amplitude_rad_s * std::sin(2.0 * kPi * frequency_hz * t + phase_rad);
  }
  double v_dot(double t) const {
    const double w = 2.0 * kPi * frequency_hz;
    return amplitude_rad_s * w * std::cos(w * t + phase_rad);
  }
};

/// Everything one inner-loop run needs besides its disturbance and initial state.
struct InnerLoopOptions {
  AdrcAxisParams params{};        ///< ESO, NLSEF (and the unused outer loop) gains
  double b_true = 500.0;          ///< the plant's gain 1/I [1/(kg·m²)] (Theorem 2: = b0)
  double sample_period_s = 1e-3;  ///< T [s]
  SineRateReference reference{};  ///< v(t)
};

/// The loop's state at a sample: plant rate x1 [rad/s] and ESO state (z1 [rad/s], z2 [rad/s²]).
/// The total disturbance f is the disturbance's (the caller's) state.
template <class S>
struct InnerLoopStateOf {
  S x1{0.0}, z1{0.0}, z2{0.0};
};

/// What the disturbance gives the loop at sample k: f[k] [rad/s²] and ∫_{t_k}^{t_k+T} f [rad/s].
template <class S>
struct InnerLoopForcingOf {
  S f{0.0};
  S f_integral{0.0};
};

/// One sample: the reference, the state before the update and the command.
template <class S>
struct InnerLoopSampleOf {
  double t_s = 0.0;
  double v = 0.0;      ///< v[k] [rad/s]
  double v_dot = 0.0;  ///< v'[k] [rad/s²]
  S x1{0.0};           ///< x1[k] [rad/s]
  S z1{0.0}, z2{0.0};  ///< z[k], the observer state the command used
  S f{0.0};            ///< f[k] [rad/s²]
  S torque_Nm{0.0};    ///< u[k] of (20)
};
using InnerLoopSample = InnerLoopSampleOf<double>;

/// The per-sample observables of Theorem 2 and the ESO.
template <class S>
struct InnerLoopObservablesOf {
  S zeta{0.0};           ///< ζ = v - z1 [rad/s]
  S e1{0.0};             ///< z1 - x1 [rad/s]
  S e2{0.0};             ///< z2 - f [rad/s²]
  S drive{0.0};          ///< v' + β1·e1, bounded by M1 in (23) [rad/s²]
  S v3{0.0};             ///< ½ζ²
  S v3_dot_closed{0.0};  ///< ζ·(v' + β1·e1) - α1·ζ·fal(ζ, σ1, δ2)
};
using InnerLoopObservables = InnerLoopObservablesOf<double>;

/// ζ = v - z1 of a sample (the quantity zeta-peak maximises).
template <class S>
S inner_loop_zeta(const InnerLoopSampleOf<S>& s) {
  return S(s.v - s.z1);
}

/// The ESO errors (e1, e2) = (z1 - x1, z2 - f) of a sample.
template <class S>
std::array<S, 2> inner_loop_eso_errors(const InnerLoopSampleOf<S>& s) {
  return {S(s.z1 - s.x1), S(s.z2 - s.f)};
}

/// Every observable of sample `s` under the gains `p`.
template <class S>
InnerLoopObservablesOf<S> inner_loop_observables(const AdrcAxisParams& p,
                                                 const InnerLoopSampleOf<S>& s) {
  InnerLoopObservablesOf<S> o;
  o.zeta = inner_loop_zeta(s);
  const std::array<S, 2> e = inner_loop_eso_errors(s);
  o.e1 = e[0];
  o.e2 = e[1];
  o.drive = inner_loop_drive(p.eso, S(s.v_dot), o.e1);
  o.v3 = inner_loop_v3(o.zeta);
  o.v3_dot_closed = inner_loop_v3_dot_closed_form(p.eso, p.nlsef, o.zeta, S(s.v_dot), o.e1);
  return o;
}

/// The sampled inner loop on scalar `S` (double, an AD scalar, an interval): the real
/// qc::AdrcAxisControllerOf<S> and the exact zero-order-hold plant step (14).
template <class S>
class InnerLoopStepperOf {
 public:
  /// Throws InvalidInput for invalid gains or period (the controller's checks).
  explicit InnerLoopStepperOf(const InnerLoopOptions& options)
      : options_(options),
        controller_(options.params.template cast<S>(), S(options.sample_period_s), false),
        b_true_(options.b_true),
        sample_period_s_(options.sample_period_s) {
    controller_.reset();
  }

  /// The loop with gains, plant gain b and period T on scalar `S` (a certifier's boxes of
  /// gains and periods); only advance() applies (it has no reference v(t) of its own).
  InnerLoopStepperOf(const AdrcAxisParamsOf<S>& params, const S& b_true, const S& sample_period_s)
      : controller_(params, sample_period_s, false),
        b_true_(b_true),
        sample_period_s_(sample_period_s) {
    controller_.reset();
  }

  /// Starts from `x` (the paper's runs: x1 = x1(0), ESO at z = 0).
  void reset(const InnerLoopStateOf<S>& x) {
    controller_.reset(x.z1, x.z2);
    x1_ = x.x1;
  }

  /// Sample k: the command from z[k], the ESO update to z[k+1] and the plant to x1[k+1].
  /// `forcing` is f[k] and ∫f over [t_k, t_k + T] (see the file comment).
  InnerLoopSampleOf<S> step(long k, const InnerLoopForcingOf<S>& forcing) {
    const double T = options_.sample_period_s;
    InnerLoopSampleOf<S> s;
    s.t_s = double(k) * T;
    s.v = options_.reference.v(s.t_s);
    s.v_dot = options_.reference.v_dot(s.t_s);
    s.x1 = x1_;
    s.f = forcing.f;
    const AxisCommandOf<S> c = advance(S(s.v), forcing);
    s.z1 = c.z1;
    s.z2 = c.z2;
    s.torque_Nm = c.torque_Nm;
    return s;
  }

  /// The loop's one sample for rate reference v[k] = `v`: the command (20) from z[k], the ESO
  /// update (16)-(17) to z[k+1] with the measured x1[k], and the plant (14) to x1[k+1] with the
  /// torque held (`forcing` as in step()). Returns the command (with the z[k] it used).
  AxisCommandOf<S> advance(const S& v, const InnerLoopForcingOf<S>& forcing) {
    const AxisCommandOf<S> c = command(v);
    apply(c.torque_Nm, forcing);
    return c;
  }
  /// The first half of advance(): the command (20) from z[k] for reference v (no state change).
  AxisCommandOf<S> command(const S& v) const { return controller_.rate_command(v); }
  /// The second half of advance(): the ESO update (16)-(17) with the measured x1[k] and the
  /// torque u, and the plant (14) to x1[k+1] with u held. advance() applies the command it
  /// computed; a set-valued analysis may apply a torque it re-seeded as its own variable (the
  /// torque enters both the observer and the plant, and an interval derivative used twice
  /// does not cancel).
  void apply(const S& torque_Nm, const InnerLoopForcingOf<S>& forcing) {
    controller_.observe(x1_, torque_Nm);  // (16)-(17), input = the torque
    x1_ = inner_loop_plant_zoh_step(x1_, forcing.f_integral, b_true_, torque_Nm, sample_period_s_);
  }

  /// The state x1[k], z[k] before the next step.
  InnerLoopStateOf<S> state() const {
    return {x1_, controller_.eso().z1(), controller_.eso().z2()};
  }

 private:
  InnerLoopOptions options_{};
  AdrcAxisControllerOf<S> controller_;
  S b_true_;           ///< b of (14) [1/(kg·m²)]
  S sample_period_s_;  ///< T [s]
  S x1_{0.0};
};
using InnerLoopStepper = InnerLoopStepperOf<double>;

}  // namespace qc
