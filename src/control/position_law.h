// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The arctan-saturated position virtual control, equations (9) and (10) of the paper, and the
/// project's z law of the same form (shared/paper-notes.md §3: the paper does not give it).
///
///   τ = -m·atan(k·x̃1 + l·x̃2) - n·atan(l·x̃2) + ẍ^d                 (9), (10)
///
/// with x̃1 = x - x^d, x̃2 = ẋ - ẋ^d. |τ - ẍ^d| < (m + n)·π/2 for every state: the saturation
/// bound. The error system (7)-(8) under (9) is x̃1' = x̃2, x̃2' = τ - ẍ^d (the paper prints (8)
/// with a single dot on x^d: erratum E1 in proofs/errata.md).

#include <array>
#include <cmath>
#include <string>

#include "quadcert/control/gain_scalar.h"
#include "quadcert/core/scalar.h"

namespace qc {

/// Gains of one position axis on scalar `S`: m_i, n_i, k_i, l_i of (9)/(10). Table 1 for x and
/// y. A template of the scalar so that a certifier can bisect boxes of gains (qc::Interval)
/// and a search differentiate with respect to them (qc::AutoDiff); qc::PositionAxisGains is
/// the `double` instantiation.
template <class S>
struct PositionAxisGainsOf {
  S m = S(5.0);
  S n = S(0.5);
  S k = S(2.3);
  S l = S(7.5);
  /// Throws InvalidInput unless every gain is finite and > 0 (Theorem 1's hypothesis). Defined
  /// for the `double` instantiation.
  void validate(const std::string& prefix) const;
  /// The saturation bound (m + n)·π/2 on |τ - ẍ^d|. [m/s²]
  S saturation_bound() const { return (m + n) * kPi / 2.0; }
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const PositionAxisGainsOf&) const = default;
  /// The same gains on scalar `T`.
  template <class T>
  PositionAxisGainsOf<T> cast() const {
    return {T(m), T(n), T(k), T(l)};
  }
};
using PositionAxisGains = PositionAxisGainsOf<double>;
template <>
void PositionAxisGainsOf<double>::validate(const std::string& prefix) const;

/// Gains of the three position axes; defaults: Table 1 (x, y) and the notes' z law.
struct PositionGains {
  std::array<PositionAxisGains, 3> axis{PositionAxisGains{5.0, 0.5, 2.3, 7.5},
                                        PositionAxisGains{5.0, 0.5, 2.3, 7.6},
                                        PositionAxisGains{5.0, 0.5, 2.3, 7.5}};
  void validate(const std::string& prefix = "position") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const PositionGains&) const = default;
};

/// The argument k·x̃1 + l·x̃2 of the first arctangent of (9)/(10) (the sliding variable).
template <class G, class S>
MixedScalar<G, S> sliding_argument(const PositionAxisGainsOf<G>& g, const S& e1, const S& e2) {
  using R = MixedScalar<G, S>;
  return R(g.k * e1 + g.l * e2);
}

/// The argument l·x̃2 of the second arctangent of (9)/(10).
template <class G, class S>
MixedScalar<G, S> velocity_argument(const PositionAxisGainsOf<G>& g, const S& e2) {
  using R = MixedScalar<G, S>;
  return R(g.l * e2);
}

/// (9)/(10) from its two arctangents, `atan_s` = atan(sliding_argument), `atan_w` =
/// atan(velocity_argument): τ = -m·atan_s - n·atan_w + ẍ^d [m/s²]. Lets a caller that needs
/// the arctangents anyway (the Lyapunov checker's V1) evaluate them once.
template <class G, class S, class A = double>
MixedScalar<G, S, A> position_law_from_atans(const PositionAxisGainsOf<G>& g, const S& atan_s,
                                             const S& atan_w, const A& accel_ref) {
  using R = MixedScalar<G, S, A>;
  return R(-g.m * atan_s - g.n * atan_w + accel_ref);
}

/// Virtual control (9)/(10): `e1` = position error x̃1 [m], `e2` = velocity error x̃2 [m/s],
/// `accel_ref` = ẍ^d [m/s²]. Returns τ [m/s²].
template <class G, class S, class A = double>
MixedScalar<G, S, A> position_virtual_control(const PositionAxisGainsOf<G>& g, const S& e1,
                                              const S& e2, const A& accel_ref) {
  using std::atan;
  using R = MixedScalar<G, S>;
  return position_law_from_atans(g, R(atan(sliding_argument(g, e1, e2))),
                                 R(atan(velocity_argument(g, e2))), accel_ref);
}

}  // namespace qc
