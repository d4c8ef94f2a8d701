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
/// Templated on the scalar: the branch is chosen on value_of(e).
template <class S>
S fal(const S& e, double alpha, double delta) {
  using std::abs;
  using std::pow;
  const double ev = value_of(e);
  if (std::abs(ev) <= delta) {
    if (delta == 0.0) return e * 0.0;  // e == 0 exactly
    return e / (alpha == 0.5 ? std::sqrt(delta) : std::pow(delta, 1.0 - alpha));
  }
  // α = 1/2 is the paper's choice in (17) and the notes' σ1: sqrt is exact and several times
  // faster than pow.
  if (alpha == 0.5) {
    using std::sqrt;
    return sqrt(abs(e)) * sign_of(e);
  }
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
