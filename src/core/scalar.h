// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What the templated equations need of a scalar type. The same model and Lyapunov code runs
/// on `double` (simulation), an automatic-differentiation scalar (gradients, see
/// core/autodiff.h) and an interval type (certification). Branches in piecewise functions
/// (fal, sign) are taken on `value_of(x)`; a scalar type whose branches cannot be decided from
/// one value (an interval) provides its own overload of the piecewise function.

#include <cmath>

namespace qc {

/// What the equations need to know of a scalar type beyond arithmetic: its point value, used
/// to pick the branch of a piecewise function. Specialised for each scalar type (here double;
/// core/autodiff.h for the AD scalar). A class template, so that specialisations declared after
/// the templated equations are still found when they are instantiated.
template <class S, class Enable = void>
struct ScalarTraits;

template <>
struct ScalarTraits<double> {
  static double value(double x) { return x; }
};

/// True for the interval scalars (core/interval.h, core/mpfi_interval.h specialise it): the
/// piecewise functions of the model have interval overloads for them that decide branches
/// soundly instead of on one value.
template <class S>
inline constexpr bool kIsIntervalScalar = false;

/// A scalar whose values are enclosures (see kIsIntervalScalar).
template <class S>
concept IntervalScalar = kIsIntervalScalar<S>;

/// The point value of a scalar.
template <class S>
double value_of(const S& x) {
  return ScalarTraits<S>::value(x);
}

/// Shared constants of the equations (not tunable parameters).
inline constexpr double kPi = 3.14159265358979323846;

/// x², as its own function so that an interval scalar can evaluate it without the dependency
/// problem of x·x (core/interval.h overloads it). Generic code writes square(x), not x * x,
/// where the argument can straddle zero.
template <class S>
S square(const S& x) {
  return x * x;
}

/// sign(x) in {-1, 0, 1}, as a plain number (its derivative is zero almost everywhere).
template <class S>
double sign_of(const S& x) {
  const double v = value_of(x);
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

}  // namespace qc
