// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Nonlinear state error feedback, equation (20):
///
///   u = (α1·fal(ζ, σ1, δ2) - z2) / b0,     ζ = v - z1
///
/// v is the rate reference from the outer loop (24) [rad/s]; z1, z2 come from the ESO. With b0
/// the estimate of 1/I, u is the commanded torque [N·m] (shared/paper-notes.md §3). Table 2
/// calls α1 η1.

#include <string>

#include "quadcert/control/gain_scalar.h"
#include "quadcert/model/fal.h"

namespace qc {

/// Gains of (20) on scalar `S` (see control/eso.h for why gains are templates of the scalar;
/// the exponent σ1 enters fal as value_of(sigma1)).
template <class S>
struct NlsefGainsOf {
  S alpha1 = S(15.0);  ///< α1 (η1 in Table 2) [(rad/s)^(1-σ1) / s]
  S sigma1 = S(0.5);   ///< σ1, exponent of fal (notes' default)
  S delta2 = S(0.01);  ///< δ2, fal breakpoint [rad/s] (notes' default)
  /// Throws InvalidInput naming `prefix`.key unless α1 > 0, σ1 in (0, 1], δ2 >= 0. Defined for
  /// the `double` instantiation.
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const NlsefGainsOf&) const = default;
  /// The same gains on scalar `T`.
  template <class T>
  NlsefGainsOf<T> cast() const {
    return {T(alpha1), T(sigma1), T(delta2)};
  }
};
using NlsefGains = NlsefGainsOf<double>;
template <>
void NlsefGainsOf<double>::validate(const std::string& prefix) const;

/// (20): the commanded torque for rate reference v and ESO state (z1, z2); `b0` is the ESO's.
template <class G, class B, class S>
MixedScalar<G, B, S> nlsef(const NlsefGainsOf<G>& g, const B& b0, const S& v, const S& z1,
                           const S& z2) {
  using R = MixedScalar<G, B, S>;
  return R((g.alpha1 * fal(R(v - z1), value_of(g.sigma1), g.delta2) - z2) / b0);
}

}  // namespace qc
