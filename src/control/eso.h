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
/// Discretised by forward Euler at the sample period T (shared/paper-notes.md §3): at sample k
/// the controller uses z[k], then z[k+1] = z[k] + T·(right side with the measurement and u[k]).

#include <array>
#include <string>

#include "model/fal.h"

namespace qc {

/// Gains of (16)-(17). Table 2 calls β1, β2 γ1, γ2.
struct EsoGains {
  double beta1 = 1.4e3;  ///< β1 [1/s]
  double beta2 = 2.9e4;  ///< β2 [rad^0.5 / s^2.5 for α = 0.5]
  double b0 = 5.0e2;     ///< b0, estimate of 1/I [1/(kg·m²)]
  double alpha = 0.5;    ///< exponent of fal in (17); 0.5 in the paper
  double delta1 = 0.01;  ///< δ1, fal breakpoint [rad/s] (notes' default)
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const EsoGains&) const = default;
};

/// Right side of (16)-(17) at observer state (z1, z2), measurement x1 and input u.
template <class S>
std::array<S, 2> eso_rhs(const EsoGains& g, const S& z1, const S& z2, const S& x1, const S& u) {
  const S e1 = z1 - x1;
  return {z2 - g.beta1 * e1 + g.b0 * u, -g.beta2 * fal(e1, g.alpha, g.delta1)};
}

/// The discrete nonlinear ESO as the simulator runs it (forward Euler of (16)-(17)).
class NonlinearEso {
 public:
  NonlinearEso(const EsoGains& gains, double sample_period_s);
  /// Sets the observer state; the paper's runs start from z = 0.
  void reset(double z1 = 0.0, double z2 = 0.0);
  /// One sample: z[k+1] = z[k] + T·rhs(z[k], measured_rate, input). [rad/s], [N·m]
  void update(double measured_rate, double input);
  double z1() const { return z_[0]; }  ///< estimate of x1 (angle rate) [rad/s]
  double z2() const { return z_[1]; }  ///< estimate of f (total disturbance) [rad/s²]
  const EsoGains& gains() const { return gains_; }
  double sample_period_s() const { return sample_period_s_; }

 private:
  EsoGains gains_;
  double sample_period_s_;
  std::array<double, 2> z_{};
};

}  // namespace qc
