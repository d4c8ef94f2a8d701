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

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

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

namespace fal_detail {
/// fal at a point interval `p` with a point interval δ: the branch is decided exactly (both are
/// points), the value enclosed by the interval operations.
template <IntervalScalar I>
I fal_at_point(const I& p, double alpha, const I& delta) {
  using std::abs;
  const I a = abs(p);
  if (certainly_le(a, delta)) {                      // |p| <= δ: the linear branch
    if (certainly_le(delta, I(0.0))) return I(0.0);  // δ = 0: then p = 0
    return p / pow(delta, 1.0 - alpha);
  }
  const I m = pow(a, alpha);
  return certainly_lt(p, I(0.0)) ? -m : m;
}
}  // namespace fal_detail

/// fal on an interval e with an interval δ >= 0 (the certifier bisects δ). fal is
/// non-decreasing in e (Notations) and, for e >= 0, non-increasing in δ (e^α for δ < e,
/// e·δ^(α-1) >= e^α for δ >= e, decreasing in δ as α <= 1); it is odd, so for e < 0 it is
/// non-decreasing in δ. Its range over the box is therefore [fal(e_lo, δ'), fal(e_hi, δ'')]
/// with δ' = δ_hi if e_lo >= 0 else δ_lo, and δ'' = δ_lo if e_hi >= 0 else δ_hi: two point
/// evaluations whose branches are decided exactly. Throws qc::InvalidInput if δ can be < 0.
template <IntervalScalar I>
I fal(const I& e, double alpha, const I& delta) {
  const I zero(0.0);
  if (certainly_lt(lower_point(delta), zero)) throw InvalidInput("fal: interval delta below 0");
  const I d_lo = lower_point(delta), d_hi = upper_point(delta);
  const I e_lo = lower_point(e), e_hi = upper_point(e);
  const I lo = fal_detail::fal_at_point(e_lo, alpha, certainly_lt(e_lo, zero) ? d_lo : d_hi);
  const I hi = fal_detail::fal_at_point(e_hi, alpha, certainly_lt(e_hi, zero) ? d_hi : d_lo);
  return hull(lo, hi);
}

/// fal on an interval e with a point δ: [fal(e_lo), fal(e_hi)] by monotonicity, each bound's
/// branch decided exactly; chosen over the generic template for every interval scalar.
template <IntervalScalar I>
I fal(const I& e, double alpha, double delta) {
  return fal(e, alpha, I(delta));
}

/// Inverse of fal on e >= 0: the e >= 0 with fal(e, α, δ) = y, for y >= 0. Used to turn the
/// bound fal(ζ0) = M1/α1 of the paper's condition (23) into ζ0. [same unit as e]
inline double fal_inverse_nonnegative(double y, double alpha, double delta) {
  const double knee = delta > 0.0 ? std::pow(delta, alpha) : 0.0;  // fal(δ)
  if (y <= knee) return y * std::pow(delta, 1.0 - alpha);
  return std::pow(y, 1.0 / alpha);
}

}  // namespace qc
