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

/// The point value of a scalar, used to pick the branch of a piecewise function.
inline double value_of(double x) { return x; }

/// Shared constants of the equations (not tunable parameters).
inline constexpr double kPi = 3.14159265358979323846;

/// sign(x) in {-1, 0, 1}, as a plain number (its derivative is zero almost everywhere).
template <class S>
double sign_of(const S& x) {
  const double v = value_of(x);
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

}  // namespace qc
