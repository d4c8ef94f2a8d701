// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The PD outer loop, equation (24): v = kp·(ε + T_D·ε'), ε = ρ - angle.
///
/// Discrete form (shared/paper-notes.md §3): ε'[k] = (ρ[k] - ρ[k-1])/T - measured rate, with
/// ρ' = 0 at the first sample, so that no measured angle is differentiated. For the yaw axis
/// the error and the target increment are wrapped to (-π, π].

#include <string>

#include "control/gain_scalar.h"

namespace qc {

/// Gains of (24) on scalar `S` (see control/eso.h for why gains are templates of the scalar).
template <class S>
struct OuterLoopGainsOf {
  S kp = S(1.0);  ///< p of Table 2 [1/s]
  S td = S(0.1);  ///< d of Table 2, T_D [s]
  /// Throws InvalidInput naming `prefix`.key unless kp > 0 and td >= 0. Defined for the
  /// `double` instantiation.
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const OuterLoopGainsOf&) const = default;
  /// The same gains on scalar `T`.
  template <class T>
  OuterLoopGainsOf<T> cast() const {
    return {T(kp), T(td)};
  }
};
using OuterLoopGains = OuterLoopGainsOf<double>;
template <>
void OuterLoopGainsOf<double>::validate(const std::string& prefix) const;

/// One sample of (24) in the discrete form of the notes: v = kp·(ε + T_D·ε'), with
/// ε' = Δρ/T - rate. `error` = ε = ρ - angle [rad] and `target_increment` = Δρ = ρ[k] - ρ[k-1]
/// [rad] (both already wrapped to (-π, π] on the yaw axis; Δρ = 0 at the first sample),
/// `rate` = measured angle rate [rad/s], `T` = sample period [s]. Returns v [rad/s].
template <class G, class S, class P>
MixedScalar<G, S, P> outer_loop_pd(const OuterLoopGainsOf<G>& g, const S& error,
                                   const S& target_increment, const S& rate, const P& T) {
  using R = MixedScalar<G, S, P>;
  const R error_rate = R(target_increment / T - rate);
  return R(g.kp * (error + g.td * error_rate));  // (24)
}

class OuterLoopPd {
 public:
  OuterLoopPd(const OuterLoopGains& gains, double sample_period_s, bool wrap_angle);
  void reset();
  /// One sample of (24): target ρ [rad], measured angle [rad] and rate [rad/s] -> v [rad/s].
  double step(double target_rad, double angle_rad, double rate_rad_s);
  const OuterLoopGains& gains() const { return gains_; }

 private:
  OuterLoopGains gains_;
  double sample_period_s_;
  bool wrap_angle_;
  bool has_previous_ = false;
  double previous_target_rad_ = 0.0;
};

}  // namespace qc
