// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The Lyapunov function V3 of Theorem 2 for the ADRC inner loop (14)-(20), templated on the
/// scalar of the states and of the gains, and the quantities of condition (23).
///
///   ζ = v - z1 = s1 - e1,  s1 = v - x1 (21),  e1 = z1 - x1,  e2 = z2 - f
///   V3 = ½·ζ²
///   ζ' = v' + β1·e1 - α1·fal(ζ, σ1, δ2)                        (along (16), (20))
///   V3' = ζ·(v' + β1·e1) - α1·ζ·fal(ζ, σ1, δ2)                  (proof of Theorem 2)
///
/// ζ' follows from (16) and (20) alone: z1' = z2 - β1 e1 + b0 u and b0·u = α1 fal(ζ) - z2 give
/// ζ' = v' - z1' = v' + β1 e1 - α1 fal(ζ) whatever the plant's true gain (proofs/theorem2.md);
/// exact b0 enters only through e1 (18).
///
/// Condition (23): with M1 = max |v' + β1·e1|, V3' <= |ζ|·(M1 - α1·|fal(ζ)|) < 0 whenever
/// |fal(ζ)| > M1/α1, i.e. |ζ| > ζ0* with fal(ζ0*) = M1/α1. Units: ζ, v, e1 [rad/s]; v' [rad/s²].

#include <cmath>

#include "quadcert/control/eso.h"
#include "quadcert/control/gain_scalar.h"
#include "quadcert/control/nlsef.h"
#include "quadcert/model/fal.h"

namespace qc {

/// V3 = ½ζ², ζ = v - z1.
template <class S>
S inner_loop_v3(const S& zeta) {
  return 0.5 * zeta * zeta;
}

/// v' + β1·e1, the term bounded by M1 in (23). [rad/s²] The gains may be a scalar of their own
/// (qc::MixedScalar, control/gain_scalar.h): intervals of gains for the certifier.
template <class G, class S>
MixedScalar<G, S> inner_loop_drive(const EsoGainsOf<G>& eso, const S& v_dot, const S& e1) {
  using R = MixedScalar<G, S>;
  return R(v_dot + eso.beta1 * e1);
}

/// ζ' = v' + β1·e1 - α1·fal(ζ, σ1, δ2). [rad/s²]
template <class G, class S>
MixedScalar<G, S> inner_loop_zeta_dot(const EsoGainsOf<G>& eso, const NlsefGainsOf<G>& nl,
                                      const S& zeta, const S& v_dot, const S& e1) {
  using R = MixedScalar<G, S>;
  return R(inner_loop_drive(eso, v_dot, e1) -
           nl.alpha1 * fal(R(zeta), value_of(nl.sigma1), nl.delta2));
}

/// The proof's closed form V3' = ζ·(v' + β1·e1) - α1·ζ·fal(ζ, σ1, δ2).
template <class G, class S>
MixedScalar<G, S> inner_loop_v3_dot_closed_form(const EsoGainsOf<G>& eso, const NlsefGainsOf<G>& nl,
                                                const S& zeta, const S& v_dot, const S& e1) {
  using R = MixedScalar<G, S>;
  return R(zeta * inner_loop_drive(eso, v_dot, e1) -
           nl.alpha1 * zeta * fal(R(zeta), value_of(nl.sigma1), nl.delta2));
}

/// Condition (23) as a margin: α1·fal(ζ0, σ1, δ2) - M1, positive where (23) holds for the
/// chosen ζ0 and the bound M1 on |v' + β1·e1| (gain-region's theorem2-23 certifies it on boxes;
/// condition23_alpha1_min below is its root in α1, which lyapunov-check reports).
template <class G, class S>
MixedScalar<G, S> condition23_margin(const NlsefGainsOf<G>& nl, const S& m1, const S& zeta0) {
  using R = MixedScalar<G, S>;
  return R(nl.alpha1 * fal(R(zeta0), value_of(nl.sigma1), nl.delta2) - m1);
}

/// ζ0* = fal⁻¹(M1/α1): the smallest ζ0 for which (23) holds with the given α1 (V3' < 0 for
/// every |ζ| > ζ0*). [rad/s]
inline double condition23_zeta0(const NlsefGains& nl, double m1) {
  return fal_inverse_nonnegative(m1 / nl.alpha1, nl.sigma1, nl.delta2);
}

/// The smallest α1 that (23) allows for a chosen ζ0 > 0: M1 / fal(ζ0). (23) asks α1 > this,
/// i.e. condition23_margin > 0.
inline double condition23_alpha1_min(const NlsefGains& nl, double m1, double zeta0) {
  return m1 / fal(zeta0, nl.sigma1, nl.delta2);
}

/// At one sampled point, the smallest α1 for which the closed-form V3' < 0 there (ζ ≠ 0):
/// V3' = ζ·g - α1·ζ·fal(ζ) < 0  ⟺  α1 > ζ·g / (ζ·fal(ζ)) = g / fal(ζ), g = v' + β1·e1.
inline double pointwise_alpha1_min(const NlsefGains& nl, double zeta, double drive) {
  return drive / fal(zeta, nl.sigma1, nl.delta2);
}

}  // namespace qc
