// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Discrete extended state observers (ESOs) of the first-order inner-loop plant (13)-(15):
///
///   ẋ1 = f + b0·u,   ḟ = ω,   measurement y = x1 (+ noise),
///
/// behind one interface, so that the estimator benchmark (estimators/bench.h) compares them on
/// equal terms and a user can add one (derive from Estimator, add an EstimatorKind and a case
/// in make_estimator()).
///
/// Timing convention (the simulator's, shared/paper-notes.md §3): at sample k the caller reads
/// z[k] (z1(), z2()), then calls update(y[k], u[k]) which computes z[k+1]. Between samples y
/// and u are held (zero-order hold).
///
/// The estimators:
///  - kNonlinearEuler ("nleso-euler"): the paper's ESO (16)-(17) with fal, forward Euler: a thin
///    wrapper of qc::NonlinearEso (control/eso.h), the very class the simulator runs.
///  - kNonlinearHeun ("nleso-heun"): the same right side qc::eso_rhs, integrated by Heun's
///    method (explicit trapezoidal RK2) with y and u held over the step: separates the
///    observer from its discretisation.
///  - kLinearEuler ("leso-euler"): the linear ESO with bandwidth parameterisation
///    β1 = 2ω0, β2 = ω0² (Gao 2003), forward Euler.
///  - kLinearZoh ("leso-zoh"): the same linear ESO discretised exactly under zero-order hold
///    of y and u (closed-form matrix exponential, see zoh_transition()).

#include <array>
#include <memory>
#include <string>

#include "quadcert/control/eso.h"

namespace qc {

/// Gains of the linear ESO  ż1 = z2 - β1·e1 + b0·u,  ż2 = -β2·e1,  e1 = z1 - y, with the
/// bandwidth parameterisation β1 = 2ω0, β2 = ω0² (both observer poles at s = -ω0).
struct LinearEsoGains {
  double omega0_rad_s = 700.0;                                  ///< observer bandwidth ω0 [rad/s]
  double b0 = 5.0e2;                                            ///< b0 [1/(kg·m²)]
  double beta1() const { return 2.0 * omega0_rad_s; }           ///< [1/s]
  double beta2() const { return omega0_rad_s * omega0_rad_s; }  ///< [1/s²]
  void validate(const std::string& prefix) const;
};

/// Right side of the linear ESO at observer state (z1, z2), measurement y and input u.
/// Written once, templated on the scalar like qc::eso_rhs. [rad/s², rad/s³]
template <class S>
std::array<S, 2> linear_eso_rhs(const LinearEsoGains& g, const S& z1, const S& z2, const S& y,
                                const S& u) {
  const S e1 = z1 - y;
  return {z2 - g.beta1() * e1 + g.b0 * u, -g.beta2() * e1};
}

/// One forward-Euler step of an observer with y, u held: z[k+1] = z[k] + T·rhs(z[k]), where
/// `rhs(z1, z2)` is the observer's right side (eso_rhs or linear_eso_rhs with y, u bound).
/// Templated on the scalar so that discrete_stability takes the map's Jacobian by AD.
template <class S, class Rhs>
std::array<S, 2> observer_euler_step(const Rhs& rhs, const std::array<S, 2>& z, double t) {
  const auto d = rhs(z[0], z[1]);
  return {S(z[0] + t * d[0]), S(z[1] + t * d[1])};
}

/// One Heun (explicit trapezoidal RK2) step of an observer with y, u held:
///   k1 = rhs(z[k]),  k2 = rhs(z[k] + T·k1),  z[k+1] = z[k] + T/2·(k1 + k2).
template <class S, class Rhs>
std::array<S, 2> observer_heun_step(const Rhs& rhs, const std::array<S, 2>& z, double t) {
  const auto k1 = rhs(z[0], z[1]);
  const S p1 = z[0] + t * k1[0];
  const S p2 = z[1] + t * k1[1];
  const auto k2 = rhs(p1, p2);
  return {S(z[0] + 0.5 * t * (k1[0] + k2[0])), S(z[1] + 0.5 * t * (k1[1] + k2[1]))};
}

/// Row-major 2x2 matrix.
using Matrix2d = std::array<std::array<double, 2>, 2>;

/// Closed-form state transition Φ = exp(A·T) of the linear ESO's error system
/// A = [[-β1, 1], [-β2, 0]] with β1 = 2ω0, β2 = ω0². A has the double eigenvalue -ω0 and
/// (A + ω0·I)² = 0 (Cayley-Hamilton), hence
///
///   exp(A·T) = e^(-ω0·T) · (I + T·(A + ω0·I))
///            = e^(-ω0·T) · [[1 - ω0·T, T], [-ω0²·T, 1 + ω0·T]].
Matrix2d zoh_transition(const LinearEsoGains& g, double sample_period_s);

/// One estimator of (x1, f) from samples of y and u.
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Sets the state to (z1, z2). [rad/s], [rad/s²]
  virtual void reset(double z1, double z2) = 0;
  /// One sample: from z[k] and the measurement y[k] [rad/s], input u[k] [N·m], to z[k+1].
  virtual void update(double y, double u) = 0;
  virtual double z1() const = 0;  ///< estimate of x1 [rad/s]
  virtual double z2() const = 0;  ///< estimate of the total disturbance f [rad/s²]
  virtual std::string name() const = 0;
};

enum class EstimatorKind { kNonlinearEuler, kNonlinearHeun, kLinearEuler, kLinearZoh };
/// "nleso-euler", "nleso-heun", "leso-euler", "leso-zoh"; throws InvalidInput naming `key`.
EstimatorKind parse_estimator_kind(const std::string& name, const std::string& key = "estimator");
std::string to_string(EstimatorKind kind);
/// True for the two fal-based kinds (their gains are EsoGains, δ1 matters).
bool is_nonlinear(EstimatorKind kind);

/// Everything needed to build one estimator.
struct EstimatorOptions {
  EstimatorKind kind = EstimatorKind::kNonlinearEuler;
  EsoGains nonlinear{};     ///< β1, β2, b0, α, δ1 (nonlinear kinds; Table 2 roll defaults)
  LinearEsoGains linear{};  ///< ω0, b0 (linear kinds)
  double sample_period_s = 0.001;  ///< T [s]
  /// Throws InvalidInput naming `prefix`.<key> for non-positive T or gains.
  void validate(const std::string& prefix = "estimator") const;
};

/// Builds the estimator of `options.kind`, state zero. Throws InvalidInput on bad options.
std::unique_ptr<Estimator> make_estimator(const EstimatorOptions& options);

}  // namespace qc
