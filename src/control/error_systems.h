// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The subsystems the paper's proofs are about, each written once as an Odeint-shaped system
/// (operator()(x, dxdt, t)) templated on the scalar, for lyapunov/, estimators/, the tests and
/// the falsify/ and certify/ layers:
///
///  - the position error system (7)-(9): x̃1' = x̃2, x̃2' = τ(x̃1, x̃2) - ẍ^d (+ d), with τ the
///    virtual control (9)/(10) (control/position_law.h) and an optional additive acceleration
///    perturbation d (0: the system of Theorem 1; (8) corrected, erratum E1);
///  - the inner-loop plant (14): ẋ1 = f + b·u, x1 the angle rate, f the total disturbance, b the
///    plant's true gain 1/I (b = b0 in Theorem 2), and its exact zero-order-hold step;
///  - the ESO error system (18)-(19): qc::EsoErrorSystem in control/eso.h.

#include <array>

#include "quadcert/control/eso.h"
#include "quadcert/control/gain_scalar.h"
#include "quadcert/control/position_law.h"

namespace qc {

/// x̃2' of the position error system (7)-(9) at (x̃1, x̃2) with perturbation d [m/s²].
/// Declared `inline` (a hint templates do not get by default): GCC 12 otherwise keeps it an
/// out-of-line call in the one-trajectory RK4 loop of lyapunov/subsystems.h (three calls per
/// step), which cost that path 7 % more instructions than the hand-written (9) it replaced.
template <class G, class S, class D = double>
inline MixedScalar<G, S, D> position_error_accel_perturbed(const PositionAxisGainsOf<G>& g,
                                                           const S& e1, const S& e2,
                                                           const D& d = 0.0) {
  using R = MixedScalar<G, S, D>;
  return R(position_virtual_control(g, e1, e2, 0.0) + d);
}

/// The position error system (7)-(9) of one axis as an Odeint system, state (x̃1, x̃2).
template <class G = double>
struct PositionErrorSystem {
  PositionAxisGainsOf<G> gains{};
  G accel_perturbation = G(0.0);  ///< d added to x̃2' [m/s²]
  template <class State, class Time>
  void operator()(const State& x, State& dxdt, const Time& /*t*/) const {
    dxdt[0] = x[1];
    dxdt[1] = position_error_accel_perturbed(gains, x[0], x[1], accel_perturbation);
  }
};

/// Right side of the inner-loop plant (14): ẋ1 = f + b·u, with `b` the true input gain 1/I
/// [1/(kg·m²)], `f` the total disturbance [rad/s²] and `u` the torque [N·m].
template <class B, class S>
MixedScalar<B, S> inner_loop_plant_rhs(const B& b, const S& f, const S& u) {
  using R = MixedScalar<B, S>;
  return R(f + b * u);
}

/// The exact step of (14) over one sample period T [s] with u held (zero-order hold):
/// x1[k+1] = x1[k] + ∫f dt + b·u·T, with `f_integral` = ∫ f over the period [rad/s].
template <class B, class S, class P>
MixedScalar<B, S, P> inner_loop_plant_zoh_step(const S& x1, const S& f_integral, const B& b,
                                               const S& u, const P& T) {
  using R = MixedScalar<B, S, P>;
  return R(x1 + (f_integral + b * u * T));
}

/// The inner-loop plant (14) as an Odeint system with u and b held and f(t) a callable
/// [rad/s²]; state (x1).
template <class B, class F>
struct InnerLoopPlant {
  B b{};  ///< true input gain 1/I [1/(kg·m²)]
  F f{};  ///< total disturbance f(t) [rad/s²]
  B u{};  ///< held torque [N·m]
  template <class State, class Time>
  void operator()(const State& x, State& dxdt, const Time& t) const {
    (void)x;
    dxdt[0] = inner_loop_plant_rhs(b, f(t), u);
  }
};

}  // namespace qc
