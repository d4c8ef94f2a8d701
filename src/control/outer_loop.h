// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The PD outer loop, equation (24): v = kp·(ε + T_D·ε'), ε = ρ - angle.
///
/// Discrete form (shared/paper-notes.md §3): ε'[k] = (ρ[k] - ρ[k-1])/T - measured rate, with
/// ρ' = 0 at the first sample, so that no measured angle is differentiated. For the yaw axis
/// the error and the target increment are wrapped to (-π, π].

#include <cmath>
#include <string>
#include <type_traits>

#include "quadcert/control/gain_scalar.h"
#include "quadcert/core/affine_form.h"
#include "quadcert/core/angles.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/scalar.h"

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

/// An angle error wrapped to (-π, π] (core/angles.h's wrap_to_pi on `double`), on scalar `S`:
///  - AD: the wrapped point value plus (x - value_of(x)): the value is wrap_to_pi's and the
///    derivative 1;
///  - qc::Interval: every point of x is shifted by the same n·2π when wrap_to_pi picks the same
///    n for both bounds (n is non-decreasing in x, so then for every point); the result is
///    x - n·2π, as the hull of the shift by the double 2π that wrap_to_pi subtracts and by an
///    enclosure of the exact 2π, so it encloses both. An interval whose bounds need different
///    shifts straddles an odd multiple of π, where the wrap jumps by 2π: no interval of width
///    below 2π encloses the image, and the function throws qc::NumericalFailure;
///  - other interval scalars: must be points (value_of throws otherwise). [rad]
template <class S>
S wrap_angle_error(const S& x) {
  if constexpr (std::is_same_v<S, double>) {
    return wrap_to_pi(x);
  } else if constexpr (std::is_same_v<S, Interval>) {
    const double two_pi = 2.0 * kPi;  // the period wrap_to_pi uses
    const auto shift_count = [two_pi](double v) {
      return std::nearbyint((v - wrap_to_pi(v)) / two_pi);
    };
    const double n = shift_count(x.lo());
    if (shift_count(x.hi()) != n) {
      throw NumericalFailure("wrap_angle_error: the interval [" + format_number(x.lo()) + ", " +
                             format_number(x.hi()) +
                             "] straddles an odd multiple of pi, where the wrap jumps by 2 pi");
    }
    if (n == 0.0) return x;
    const Interval count(n);
    return hull(x - count * Interval(two_pi), x - count * (Interval(2.0) * pi_interval()));
  } else if constexpr (std::is_same_v<S, AffineForm>) {
    // The same shift decided on the form's range; slope 1 (the form's symbols are kept).
    const Interval wrapped = wrap_angle_error(x.range());  // throws where the wrap jumps
    const double two_pi = 2.0 * kPi;
    const double n = std::nearbyint((x.centre() - wrap_to_pi(x.centre())) / two_pi);
    (void)wrapped;
    if (n == 0.0) return x;
    const Interval count(n);
    return x - AffineForm(hull(count * Interval(two_pi), count * (Interval(2.0) * pi_interval())));
  } else {
    const double v = value_of(x);
    return S(S(wrap_to_pi(v)) + (x - S(v)));
  }
}

/// The discrete PD outer loop (24) of one axis on scalar `S` (qc::OuterLoopPd on double).
template <class S>
class OuterLoopPdOf {
 public:
  /// Throws InvalidInput for invalid gains or period (checked on the `double` instantiation;
  /// other scalars are checked where they are made).
  OuterLoopPdOf(const OuterLoopGainsOf<S>& gains, const S& sample_period_s, bool wrap_angle)
      : gains_(gains), sample_period_s_(sample_period_s), wrap_angle_(wrap_angle) {
    if constexpr (std::is_same_v<S, double>) {
      gains_.validate("outer_loop");
      require_positive("sample_period_s", sample_period_s);
    }
  }
  /// Forgets the previous target (the next sample has ρ' = 0).
  void reset() {
    has_previous_ = false;
    previous_target_rad_ = S(0.0);
  }
  /// One sample of (24): target ρ [rad], measured angle [rad] and rate [rad/s] -> v [rad/s].
  S step(const S& target_rad, const S& angle_rad, const S& rate_rad_s) {
    S error = target_rad - angle_rad;
    S target_increment = has_previous_ ? S(target_rad - previous_target_rad_) : S(0.0);
    if (wrap_angle_) {
      error = wrap_angle_error(error);
      target_increment = wrap_angle_error(target_increment);
    }
    previous_target_rad_ = target_rad;
    has_previous_ = true;
    return outer_loop_pd(gains_, error, target_increment, rate_rad_s, sample_period_s_);  // (24)
  }
  /// Continues a run that has seen target ρ[k-1] = `previous_target_rad` (the next sample
  /// differentiates the target): a set-valued analysis restarts the loop from its own state
  /// variables this way (reach/sampled_loop.h).
  void restore(const S& previous_target_rad) {
    previous_target_rad_ = previous_target_rad;
    has_previous_ = true;
  }
  /// ρ[k-1], the target of the previous sample (0 before the first) [rad].
  const S& previous_target_rad() const { return previous_target_rad_; }
  /// False until the first sample (then ρ' = 0).
  bool has_previous() const { return has_previous_; }
  const OuterLoopGainsOf<S>& gains() const { return gains_; }

 private:
  OuterLoopGainsOf<S> gains_;
  S sample_period_s_;
  bool wrap_angle_;
  bool has_previous_ = false;
  S previous_target_rad_ = S(0.0);
};
using OuterLoopPd = OuterLoopPdOf<double>;

}  // namespace qc
