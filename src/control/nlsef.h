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

#include "model/fal.h"

namespace qc {

struct NlsefGains {
  double alpha1 = 15.0;  ///< α1 (η1 in Table 2) [(rad/s)^(1-σ1) / s]
  double sigma1 = 0.5;   ///< σ1, exponent of fal (notes' default)
  double delta2 = 0.01;  ///< δ2, fal breakpoint [rad/s] (notes' default)
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const NlsefGains&) const = default;
};

/// (20): the commanded torque for rate reference v and ESO state (z1, z2).
template <class S>
S nlsef(const NlsefGains& g, double b0, const S& v, const S& z1, const S& z2) {
  return (g.alpha1 * fal(S(v - z1), g.sigma1, g.delta2) - z2) / b0;
}

}  // namespace qc
