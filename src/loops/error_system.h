// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The position error system (7)-(9) with an additive acceleration disturbance d, as an
/// Odeint-shaped system templated on the scalar, and one fixed RK4 step of it taken with
/// Boost.Odeint's runge_kutta4 (the simulator's stepper). Every analysis integrates the error
/// system with this one step: lyapunov/ on qc::Fast<W> lanes (the lockstep checker), falsify/
/// on double (re-simulation, NLopt, random) and on an AD scalar (the Ipopt transcription):
///
///   x̃1' = x̃2,   x̃2' = τ(x̃1, x̃2) - ẍ^d + d                       (7)-(9), d additive
///
/// x̃2' is qc::position_error_accel_perturbed (control/error_systems.h), i.e. (7)-(9) written
/// once; this functor only makes d a function of time. The same step runs on double (re-simulation,
/// NLopt, random) and on an AD scalar (the Ipopt transcription's exact Jacobian). Units: x̃1 [m], x̃2
/// [m/s], d [m/s²].
///
/// The step is Odeint's generic runge_kutta4: stages x + (h/2)·k1, x + (h/2)·k2, x + h·k3 and
/// x + (h/6)·k1 + (h/3)·k2 + (h/3)·k3 + (h/6)·k4, whatever the scalar.

#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "quadcert/control/error_systems.h"

namespace qc {

/// (7)-(9) with d(t) = `disturbance(t)`: operator()(x, dxdt, t) for Odeint.
template <class S, class DisturbanceFn>
struct DisturbedErrorSystem {
  const PositionAxisGains* gains;
  DisturbanceFn disturbance;  ///< t -> d(t) [m/s²], returns S or double
  void operator()(const std::array<S, 2>& x, std::array<S, 2>& dxdt, double t) const {
    dxdt[0] = x[1];
    dxdt[1] = position_error_accel_perturbed(*gains, x[0], x[1], S(disturbance(t)));
  }
};

/// One RK4 step of (7)-(9) from t to t + h with d(t) given by `disturbance` (Odeint's
/// runge_kutta4, on the scalar S).
template <class S, class DisturbanceFn>
std::array<S, 2> error_system_rk4_step(const PositionAxisGains& g, const std::array<S, 2>& x,
                                       double t, double h, DisturbanceFn disturbance) {
  boost::numeric::odeint::runge_kutta4<std::array<S, 2>, double, std::array<S, 2>, double> stepper;
  std::array<S, 2> out = x;
  const DisturbedErrorSystem<S, DisturbanceFn> sys{&g, disturbance};
  stepper.do_step(sys, out, t, h);
  return out;
}

/// The same step when the caller has already evaluated the first stage dxdt = (x̃2, x̃2') at
/// (x, t) (the Lyapunov checker computes it with the arctangents V1 reuses): Odeint's
/// do_step with the given derivative, bit for bit the step above when dxdt is the system's.
template <class S, class DisturbanceFn>
std::array<S, 2> error_system_rk4_step_from(const PositionAxisGains& g, const std::array<S, 2>& x,
                                            const std::array<S, 2>& dxdt, double t, double h,
                                            DisturbanceFn disturbance) {
  boost::numeric::odeint::runge_kutta4<std::array<S, 2>, double, std::array<S, 2>, double> stepper;
  std::array<S, 2> out = x;
  const DisturbedErrorSystem<S, DisturbanceFn> sys{&g, disturbance};
  stepper.do_step(sys, out, dxdt, t, h);
  return out;
}

}  // namespace qc
