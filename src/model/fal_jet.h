// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// fal (model/fal.h) on qc::IntervalJet: its range by the interval overload and the range of
/// its derivative over the same interval, for the mean-value form of the invariant-set
/// certifier. Include this header wherever a templated equation is instantiated on an
/// IntervalJet (argument-dependent lookup then finds these overloads).
///
/// fal'(e) = δ^(α-1) on |e| < δ and α·|e|^(α-1) on |e| > δ; at |e| = δ fal has the two
/// one-sided slopes, both inside the range below. fal is Lipschitz (for δ > 0), so the mean
/// value identity F(x) - F(c) = ∫ F'(c + t(x - c)) dt · (x - c) holds with the almost-everywhere
/// derivative, and the hull of the slopes over the segment encloses the averaged one.

#include <algorithm>
#include <cstddef>

#include "quadcert/core/error.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/interval_jet.h"
#include "quadcert/core/scalar.h"
#include "quadcert/model/fal.h"

namespace qc {

/// The range of ∂fal/∂e over e ∈ E and δ ∈ Δ (α in (0, 1], Δ >= 0): [α·M^(α-1), δ_lo^(α-1)]
/// with M = max|E| where E reaches the outer branch, narrowed when E lies wholly in one
/// branch. The upper bound is +∞ when e = 0 and δ = 0 can meet (fal is not Lipschitz there).
/// On any interval scalar I (qc::Interval, qc::MpfiInterval): m and M are taken from e's
/// bounds, which are rounded outward, so I(m) <= min|E| and I(M) >= max|E|.
template <IntervalScalar I>
I fal_slope_range(const I& e, double alpha, const I& delta) {
  if (alpha == 1.0) return I(1.0);
  const double m = e.lo() > 0.0 ? e.lo() : (e.hi() < 0.0 ? -e.hi() : 0.0);  // min |e|
  const double M = std::max(-e.lo(), e.hi());                               // max |e|
  const I a(alpha);
  const I hi =
      m <= delta.hi() ? pow(lower_point(delta), alpha - 1.0) : I(a * pow(I(m), alpha - 1.0));
  const I lo =
      M > delta.lo() ? I(a * pow(I(M), alpha - 1.0)) : pow(upper_point(delta), alpha - 1.0);
  return hull(lower_point(lo), upper_point(hi));
}

/// fal on a jet: value by the interval overload, derivatives by the chain rule with
/// fal_slope_range. A breakpoint with a derivative of its own is not supported (gains are
/// constants of the jet): qc::InvalidInput.
template <std::size_t N, class I>
IntervalJet<N, I> fal(const IntervalJet<N, I>& e, double alpha, const I& delta) {
  const I value = fal(e.value(), alpha, delta);
  const I slope = fal_slope_range(e.value(), alpha, delta);
  typename IntervalJet<N, I>::Derivatives d;
  for (std::size_t i = 0; i < N; ++i) d[i] = slope * e.derivative(i);
  return IntervalJet<N, I>(value, d);
}
template <std::size_t N, class I>
IntervalJet<N, I> fal(const IntervalJet<N, I>& e, double alpha, double delta) {
  return fal(e, alpha, I(delta));
}
template <std::size_t N, class I>
IntervalJet<N, I> fal(const IntervalJet<N, I>& e, double alpha, const IntervalJet<N, I>& delta) {
  if (!delta.is_constant()) {
    throw InvalidInput("fal on an IntervalJet: the breakpoint delta must be a constant");
  }
  return fal(e, alpha, delta.value());
}

}  // namespace qc
