// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The paper's nonlinear extended state observer, equations (16)-(17), for the first-order
/// inner-loop plant (14)-(15): ẋ1 = x2 + b0·u, ẋ2 = ω, with x1 the measured angle rate and
/// x2 = f the total disturbance.
///
///   ż1 = z2 - β1·e1 + b0·u                  (16)
///   ż2 = -β2·fal(e1, α, δ1)                 (17)     e1 = z1 - x1, α = 0.5 in the paper
///
/// and its error system, with e1 = z1 - x1, e2 = z2 - x2 (b0 exact):
///
///   ė1 = e2 - β1·e1                         (18)
///   ė2 = -β2·fal(e1, α, δ1) - ω             (19)
///
/// Discretised by forward Euler at the sample period T (shared/paper-notes.md §3): at sample k
/// the controller uses z[k], then z[k+1] = z[k] + T·(right side with the measurement and u[k]).
///
/// The gains are a template of the scalar (qc::EsoGainsOf<S>), so that a certifier can bisect
/// boxes of gains (qc::Interval) and a gradient search differentiate with respect to them
/// (qc::AutoDiff); qc::EsoGains is the `double` instantiation the simulator runs. The
/// equations deduce the gain scalar and the state scalar separately (qc::MixedScalar), so
/// `double` gains work with AD or interval states.

#include <array>
#include <string>
#include <type_traits>

#include "quadcert/control/gain_scalar.h"
#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"
#include "quadcert/model/fal.h"

namespace qc {

/// Gains of (16)-(17) on scalar `S`. Table 2 calls β1, β2 γ1, γ2. The exponent α enters fal
/// as a `double` (value_of(alpha): a non-degenerate interval exponent throws, an AD exponent
/// contributes no derivative).
template <class S>
struct EsoGainsOf {
  S beta1 = S(1.4e3);  ///< β1 [1/s]
  S beta2 = S(2.9e4);  ///< β2 [rad^0.5 / s^2.5 for α = 0.5]
  S b0 = S(5.0e2);     ///< b0, estimate of 1/I [1/(kg·m²)]
  S alpha = S(0.5);    ///< exponent of fal in (17); 0.5 in the paper
  S delta1 = S(0.01);  ///< δ1, fal breakpoint [rad/s] (notes' default)
  /// Throws InvalidInput naming `prefix`.key unless β1, β2, b0 > 0, α in (0, 1], δ1 >= 0.
  /// Defined for the `double` instantiation (the edge where parameters enter).
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const EsoGainsOf&) const = default;
  /// The same gains on scalar `T` (e.g. double gains as point intervals or AD constants).
  template <class T>
  EsoGainsOf<T> cast() const {
    return {T(beta1), T(beta2), T(b0), T(alpha), T(delta1)};
  }
};
using EsoGains = EsoGainsOf<double>;
template <>
void EsoGainsOf<double>::validate(const std::string& prefix) const;

/// The sufficient stability condition the paper quotes from [30] after (19): β2 > ¾·β1².
/// ¾·β1² on scalar `S` (square(β1): no dependency problem on intervals).
template <class S>
S eso_condition_bound(const S& beta1) {
  return S(0.75 * square(beta1));
}

/// β2 - ¾·β1², positive where the condition of [30] holds (lyapunov-check's eso.condition and
/// gain-region's eso-condition both judge this one expression).
template <class S>
S eso_condition_margin(const EsoGainsOf<S>& g) {
  return S(g.beta2 - eso_condition_bound(g.beta1));
}

/// Right side of (16)-(17) at observer state (z1, z2), measurement x1 and input u.
template <class G, class S>
std::array<MixedScalar<G, S>, 2> eso_rhs(const EsoGainsOf<G>& g, const S& z1, const S& z2,
                                         const S& x1, const S& u) {
  using R = MixedScalar<G, S>;
  const R e1 = R(z1 - x1);
  return {R(z2 - g.beta1 * e1 + g.b0 * u), R(-g.beta2 * fal(e1, value_of(g.alpha), g.delta1))};
}

/// Right side of the ESO error system (18)-(19) at errors e1 = z1 - x1 [rad/s],
/// e2 = z2 - f [rad/s²] and ω = ḟ [rad/s³]: (ė1, ė2).
template <class G, class S, class W>
std::array<MixedScalar<G, S, W>, 2> eso_error_rhs(const EsoGainsOf<G>& g, const S& e1, const S& e2,
                                                  const W& omega) {
  using R = MixedScalar<G, S, W>;
  const R x = R(e1);
  return {R(e2 - g.beta1 * x), R(-g.beta2 * fal(x, value_of(g.alpha), g.delta1) - omega)};
}

/// The error system (18)-(19) as the simulator's observer update produces it: forward Euler
/// at T [s], e[k+1] = e[k] + T·(ė1, ė2)(e[k], ω[k]) (exact for the observer's part; the
/// plant's f[k+1] - f[k] is T·ω[k] up to O(T²)). Its Jacobian at e = 0 is the linearised map
/// whose spectral radius estimators/discrete_stability reports.
template <class G, class S, class W, class P>
std::array<MixedScalar<G, S, W, P>, 2> eso_error_euler_step(const EsoGainsOf<G>& g, const P& T,
                                                            const S& e1, const S& e2,
                                                            const W& omega) {
  using R = MixedScalar<G, S, W, P>;
  const auto d = eso_error_rhs(g, e1, e2, omega);
  return {R(e1 + T * d[0]), R(e2 + T * d[1])};
}

/// The error system (18)-(19) as an Odeint system: operator()(e, dedt, t) with e = (e1, e2).
/// `Omega` is a callable ω(t) [rad/s³] or a constant ω (a scalar).
template <class G, class Omega = double>
struct EsoErrorSystem {
  EsoGainsOf<G> gains{};
  Omega omega{};
  template <class State, class Time>
  void operator()(const State& e, State& dedt, const Time& t) const {
    const auto d = eso_error_rhs(gains, e[0], e[1], omega_at(t));
    dedt[0] = d[0];
    dedt[1] = d[1];
  }
  /// ω at time t.
  template <class Time>
  auto omega_at(const Time& t) const {
    if constexpr (std::is_invocable_v<const Omega&, const Time&>) {
      return omega(t);
    } else {
      (void)t;
      return omega;
    }
  }
};

/// The discrete nonlinear ESO as the simulator runs it (forward Euler of (16)-(17)), on scalar
/// `S` (qc::NonlinearEso on double).
template <class S>
class NonlinearEsoOf {
 public:
  /// Throws InvalidInput for invalid gains or period (checked on the `double` instantiation;
  /// other scalars are checked where they are made).
  NonlinearEsoOf(const EsoGainsOf<S>& gains, const S& sample_period_s)
      : gains_(gains), sample_period_s_(sample_period_s) {
    if constexpr (std::is_same_v<S, double>) {
      gains_.validate("eso");
      require_positive("sample_period_s", sample_period_s);
    }
  }
  /// Sets the observer state; the paper's runs start from z = 0.
  void reset(const S& z1 = S(0.0), const S& z2 = S(0.0)) { z_ = {z1, z2}; }
  /// One sample: z[k+1] = z[k] + T·rhs(z[k], measured_rate, input). [rad/s], [N·m]
  void update(const S& measured_rate, const S& input) {
    const auto dz = eso_rhs(gains_, z_[0], z_[1], measured_rate, input);
    z_[0] += sample_period_s_ * dz[0];
    z_[1] += sample_period_s_ * dz[1];
  }
  const S& z1() const { return z_[0]; }  ///< estimate of x1 (angle rate) [rad/s]
  const S& z2() const { return z_[1]; }  ///< estimate of f (total disturbance) [rad/s²]
  const EsoGainsOf<S>& gains() const { return gains_; }
  const S& sample_period_s() const { return sample_period_s_; }

 private:
  EsoGainsOf<S> gains_;
  S sample_period_s_;
  std::array<S, 2> z_{S(0.0), S(0.0)};
};
using NonlinearEso = NonlinearEsoOf<double>;

}  // namespace qc
