// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Han's fal function, defined in the paper's Notations:
///
///   fal(e, α, δ) = e / δ^(1-α)          for |e| <= δ,
///                  |e|^α · sign(e)      for |e| >  δ,
///
/// with α in (0, 1] and δ >= 0. δ = 0 gives |e|^α sign(e), the form the paper uses for its
/// analysis after (17). fal is continuous, odd and non-decreasing in e.

#include <cmath>

#include "core/scalar.h"

namespace qc {

/// fal(e, α, δ) of the paper's Notations. Precondition (not checked here, checked where the
/// parameters enter: the scenario and the controller constructors): 0 < α <= 1, δ >= 0.
/// Templated on the scalar: the branch is chosen on value_of(e) and value_of(δ). The
/// breakpoint δ may be `double` or the scalar of e (a gain of the scalar type, see
/// control/eso.h); the exponent α is a `double`.
template <class S, class D>
S fal(const S& e, double alpha, const D& delta) {
  using std::abs;
  using std::pow;
  using std::sqrt;
  const double ev = value_of(e);
  const double dv = value_of(delta);
  if (std::abs(ev) <= dv) {
    if (dv == 0.0) return e * 0.0;  // e == 0 exactly
    const D scale = alpha == 0.5 ? D(sqrt(delta)) : D(pow(delta, 1.0 - alpha));
    return e / scale;
  }
  // α = 1/2 is the paper's choice in (17) and the notes' σ1: sqrt is exact and several times
  // faster than pow.
  if (alpha == 0.5) return sqrt(abs(e)) * sign_of(e);
  return pow(abs(e), alpha) * sign_of(e);
}

/// Inverse of fal on e >= 0: the e >= 0 with fal(e, α, δ) = y, for y >= 0. Used to turn the
/// bound fal(ζ0) = M1/α1 of the paper's condition (23) into ζ0. [same unit as e]
inline double fal_inverse_nonnegative(double y, double alpha, double delta) {
  const double knee = delta > 0.0 ? std::pow(delta, alpha) : 0.0;  // fal(δ)
  if (y <= knee) return y * std::pow(delta, 1.0 - alpha);
  return std::pow(y, 1.0 / alpha);
}

}  // namespace qc
