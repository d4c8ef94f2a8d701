// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The Lyapunov function V1 of Theorem 1 for the position error system (7)-(8) under the
/// virtual control (9), written once and templated on the scalar.
///
///   s = k·x̃1 + l·x̃2,  w = l·x̃2,  Φ(Δ) = Δ·atan(Δ) - ½·ln(1 + Δ²)   (Φ' = atan, Φ >= 0)
///   V1 = m·Φ(s) + n·Φ(w) + ½·k·x̃2²                                    (Theorem 1, proof)
///   ∇V1 = (m·k·atan s,  m·l·atan s + n·l·atan w + k·x̃2)
///
/// Along x̃1' = x̃2, x̃2' = a (any acceleration error a):  V1' = ∇V1 · (x̃2, a); under (9) with a
/// disturbance d, a = d - q with q = m·atan s + n·atan w (position_v1_dot_disturbed_given_q).
/// Along (7)-(9), a = τ - ẍ^d = -m·atan s - n·atan w, and the proof's closed form is
///   V1' = -l·[m·atan s + n·atan w]² - k·n·x̃2·atan w                    (checked by
///   proofs/theorem1_check.cc and by hand in proofs/theorem1.md).
/// x̃1 in [m], x̃2 in [m/s], V1 in [m²/s²]·(gain units), V1' per second. The gains may be a
/// scalar of their own (qc::Interval boxes of gains for the certifier, certify/v1_decrease.h);
/// the result has the scalar of qc::MixedScalar (control/gain_scalar.h).
///
/// Forms that interval arithmetic bounds well (issue 8 §3): x̃2² is square(x̃2); Φ is even and
/// increasing in |Δ|, and its interval overload evaluates it at the bounds of |Δ| (so V1 >= 0
/// is visible on any box); the proof's k·n·x̃2·atan(l·x̃2) is the even |x̃2|·|atan(l·x̃2)|
/// (equal for l >= 0, as Theorem 1 assumes), a product of two non-negative factors. On double
/// these are the same numbers as the textbook forms (|a|·|b| = |a·b| exactly in IEEE 754).

#include <array>
#include <cmath>

#include "quadcert/control/position_law.h"
#include "quadcert/core/scalar.h"

namespace qc {

/// Φ(Δ) = Δ·atan Δ - ½·ln(1 + Δ²) when atan(Δ) is already known (the hot loop reuses it).
/// Written with log1p so that it keeps its relative accuracy for small Δ (Φ ≈ Δ²/2).
template <class S>
S atan_antiderivative_given_atan(const S& d, const S& atan_d) {
  using std::log1p;
  return d * atan_d - 0.5 * log1p(square(d));
}

/// Φ(Δ) = Δ·atan Δ - ½·ln(1 + Δ²), the antiderivative of atan with Φ(0) = 0.
template <class S>
S atan_antiderivative(const S& d) {
  using std::atan;
  return atan_antiderivative_given_atan(d, S(atan(d)));
}

/// Φ on an interval: Φ is even and increasing in |Δ| (Φ' = atan has the sign of Δ), so its
/// range is [Φ(min |Δ|), Φ(max |Δ|)]; both are the formula above on point intervals, and the
/// lower bound is clipped at 0 because Φ >= 0 everywhere.
template <IntervalScalar I>
I atan_antiderivative(const I& d) {
  using std::abs;
  using std::atan;
  const I a = abs(d);
  const I a_lo = lower_point(a), a_hi = upper_point(a);
  const I lo = atan_antiderivative_given_atan(a_lo, I(atan(a_lo)));
  const I hi = atan_antiderivative_given_atan(a_hi, I(atan(a_hi)));
  return hull(max(lo, I(0.0)), hi);
}

/// The combination of Theorem 1's V1 from Φ(s) and Φ(w): V1 = m·Φ(s) + n·Φ(w) + ½·k·x̃2²,
/// written once; position_v1 and position_v1_given_atans differ only in how they evaluate Φ.
template <class G, class S>
MixedScalar<G, S> position_v1_from_phis(const PositionAxisGainsOf<G>& g, const S& e2,
                                        const MixedScalar<G, S>& phi_s,
                                        const MixedScalar<G, S>& phi_w) {
  using R = MixedScalar<G, S>;
  return R(g.m * phi_s + g.n * phi_w + 0.5 * g.k * square(e2));
}

/// V1(x̃1, x̃2) of Theorem 1.
template <class G, class S>
MixedScalar<G, S> position_v1(const PositionAxisGainsOf<G>& g, const S& e1, const S& e2) {
  using R = MixedScalar<G, S>;
  return position_v1_from_phis(g, e2, R(atan_antiderivative(sliding_argument(g, e1, e2))),
                               R(atan_antiderivative(velocity_argument(g, e2))));
}

/// V1 when atan s and atan w are already known (the checker's hot loop has them from the RK4
/// stage): the same expression as position_v1, with Φ evaluated from the given arctangents.
template <class G, class S>
MixedScalar<G, S> position_v1_given_atans(const PositionAxisGainsOf<G>& g, const S& e1, const S& e2,
                                          const MixedScalar<G, S>& atan_s,
                                          const MixedScalar<G, S>& atan_w) {
  using R = MixedScalar<G, S>;
  return position_v1_from_phis(
      g, e2, R(atan_antiderivative_given_atan(R(sliding_argument(g, e1, e2)), atan_s)),
      R(atan_antiderivative_given_atan(R(velocity_argument(g, e2)), atan_w)));
}

/// ∇V1 from atan s and atan w: (m·k·atan s, m·l·atan s + n·l·atan w + k·x̃2).
template <class G, class S>
std::array<MixedScalar<G, S>, 2> position_v1_gradient_given_atans(const PositionAxisGainsOf<G>& g,
                                                                  const S& e2,
                                                                  const MixedScalar<G, S>& atan_s,
                                                                  const MixedScalar<G, S>& atan_w) {
  using R = MixedScalar<G, S>;
  return {R(g.m * g.k * atan_s), R(g.m * g.l * atan_s + g.n * g.l * atan_w + g.k * e2)};
}

/// ∇V1 = (∂V1/∂x̃1, ∂V1/∂x̃2).
template <class S>
std::array<S, 2> position_v1_gradient(const PositionAxisGains& g, const S& e1, const S& e2) {
  using std::atan;
  return position_v1_gradient_given_atans(g, e2, S(atan(sliding_argument(g, e1, e2))),
                                          S(atan(velocity_argument(g, e2))));
}

/// The acceleration error of the error system under (9): x̃2' = τ - ẍ^d (eq. (8) corrected,
/// erratum E1), computed with qc::position_virtual_control so that (9) is written once.
template <class S>
S position_error_accel(const PositionAxisGains& g, const S& e1, const S& e2) {
  return position_virtual_control(g, e1, e2, 0.0);
}

/// V1' along an arbitrary acceleration error a = x̃2': ∇V1 · (x̃2, a). This is what the full
/// closed loop gives (there a = actual acceleration - ẍ^d, not τ - ẍ^d).
template <class S>
S position_v1_dot_along(const PositionAxisGains& g, const S& e1, const S& e2, const S& a) {
  const auto grad = position_v1_gradient(g, e1, e2);
  return grad[0] * e2 + grad[1] * a;
}

/// The proof's closed form of V1' along (7)-(9), from atan s and atan w, in the even form
/// -l·q² - k·n·|x̃2|·|atan w| (x̃2·atan(l·x̃2) >= 0 for l >= 0; see the file comment).
template <class G, class S>
MixedScalar<G, S> position_v1_dot_closed_form_given_atan(const PositionAxisGainsOf<G>& g,
                                                         const S& e2,
                                                         const MixedScalar<G, S>& atan_s,
                                                         const MixedScalar<G, S>& atan_w) {
  using std::abs;
  using R = MixedScalar<G, S>;
  const R q = g.m * atan_s + g.n * atan_w;
  return R(-g.l * square(q) - g.k * g.n * (abs(e2) * abs(atan_w)));
}

/// q = m·atan s + n·atan w from the two arctangents: minus the acceleration error that (9)
/// commands, q = -(τ - ẍ^d) (position_law_from_atans at ẍ^d = 0; the negation is exact).
template <class G, class S>
MixedScalar<G, S> position_law_q_given_atans(const PositionAxisGainsOf<G>& g, const S& atan_s,
                                             const S& atan_w) {
  using R = MixedScalar<G, S>;
  return R(-position_law_from_atans(g, atan_s, atan_w, 0.0));
}

/// The q term without its factor l: the concave parabola -q² + d·q (a caller bounding it over
/// a range of q multiplies by l once, after choosing the points).
template <class S>
S position_v1_dot_q_parabola(const S& q, const S& d) {
  return S(-square(q) + d * q);
}

/// V1' along (7)-(8) under (9) with an acceleration disturbance d added (x̃2' = τ - ẍ^d + d =
/// d - q), written in q = position_law_q_given_atans and atan w. With ∇V1 = (m·k·atan s,
/// l·q + k·x̃2) (position_v1_gradient_given_atans: m·l·atan s + n·l·atan w = l·q),
///   V1' = m·k·atan s·x̃2 + (l·q + k·x̃2)·(d - q)
///       = l·(-q² + d·q) + (d·k·x̃2 - k·n·|x̃2|·|atan w|)
/// since m·atan s = q - n·atan w cancels the k·x̃2·q terms: the proof's closed form plus
/// d·∂V1/∂x̃2 (and x̃2·atan(l·x̃2) = |x̃2|·|atan w| for l >= 0, as in the closed form).
/// The one form of V1' under a disturbance (position_v1_dot_disturbed_given_q), in its two
/// terms: the certifier's sup over |d| <= D is the larger of d = ±D (V1' is affine in d). q
/// enters only through the concave quadratic term l·(-q² + d·q), so a caller that bounds V1'
/// over a box evaluates that term at chosen q (its vertex d/2 clipped to the box's range of q,
/// and the range's ends) on point intervals and adds the other term once: bounds exact in q,
/// much tighter than the plain enclosure, which takes -l·q² and l·d·q at different q
/// (certify/v1_decrease.cc).
///
/// The term of V1' under d that depends on q: l·(-q² + d·q).
template <class G, class S>
MixedScalar<G, S> position_v1_dot_disturbed_q_term(const PositionAxisGainsOf<G>& g, const S& q,
                                                   const S& d) {
  using R = MixedScalar<G, S>;
  return R(g.l * position_v1_dot_q_parabola(q, d));
}

/// The damping of the proof's closed form, k·n·|x̃2|·|atan w| (>= 0; V1' has it with a minus).
template <class G, class S>
MixedScalar<G, S> position_v1_damping_term(const PositionAxisGainsOf<G>& g, const S& e2,
                                           const S& atan_w) {
  using std::abs;
  using R = MixedScalar<G, S>;
  return R((g.k * g.n) * (abs(e2) * abs(atan_w)));
}

/// What the disturbance adds besides the q term, d·k·x̃2 (odd in d: -d gives its negation,
/// exactly, on every scalar).
template <class G, class S>
MixedScalar<G, S> position_v1_disturbance_push(const PositionAxisGainsOf<G>& g, const S& e2,
                                               const S& d) {
  using R = MixedScalar<G, S>;
  return R((d * g.k) * e2);
}

/// The term of V1' under d that does not depend on q: d·k·x̃2 - k·n·|x̃2|·|atan w|.
template <class G, class S>
MixedScalar<G, S> position_v1_dot_disturbed_state_term(const PositionAxisGainsOf<G>& g, const S& e2,
                                                       const S& atan_w, const S& d) {
  using R = MixedScalar<G, S>;
  return R(position_v1_disturbance_push(g, e2, d) - position_v1_damping_term(g, e2, atan_w));
}

/// V1' under d: the sum of the two terms above.
template <class G, class S>
MixedScalar<G, S> position_v1_dot_disturbed_given_q(const PositionAxisGainsOf<G>& g, const S& e2,
                                                    const S& q, const S& atan_w, const S& d) {
  using R = MixedScalar<G, S>;
  return R(position_v1_dot_disturbed_q_term(g, q, d) +
           position_v1_dot_disturbed_state_term(g, e2, atan_w, d));
}

/// The proof's closed form V1' = -l·[m·atan s + n·atan w]² - k·n·x̃2·atan w along (7)-(9).
template <class S>
S position_v1_dot_closed_form(const PositionAxisGains& g, const S& e1, const S& e2) {
  using std::atan;
  return position_v1_dot_closed_form_given_atan(g, e2, S(atan(S(g.k * e1 + g.l * e2))),
                                                S(atan(S(g.l * e2))));
}

}  // namespace qc
