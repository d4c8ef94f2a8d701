// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// qc::IntervalJet<N, I>: forward-mode differentiation on intervals of type I (qc::Interval by
/// default; qc::MpfiInterval for the MPFI recheck), an interval value and an
/// interval enclosure of each of N partial derivatives. Evaluated on a box (every input an
/// interval, seeded with a unit derivative), one pass through a templated equation gives an
/// enclosure of the function's range and of its Jacobian over the whole box: the two parts of
/// the mean-value form F(X) ⊆ F(x̂) + J(X)·(X − x̂) that the invariant-set certifier
/// (invariant/) uses instead of plain interval evaluation, whose dependency problem widens
/// a sampled loop by about 10× per two samples (the loop's z1 enters its own update twice).
///
/// Why the enclosure is sound: each operation's derivative rule (sum, product, quotient
/// rules) is an identity of real numbers; evaluated in qc::Interval arithmetic at a box it
/// encloses the rule's value at every point of the box, hence the derivative's range. A
/// piecewise function supplies the range of its derivative over an interval (fal: model/fal.h).
/// As for qc::Interval, value_of() of a non-degenerate jet throws, so that no generic code
/// picks a branch from one value; sqrt of an interval containing 0 throws (unbounded
/// derivative).

#include <array>
#include <cstddef>

#include "quadcert/core/interval.h"
#include "quadcert/core/scalar.h"

namespace qc {

template <std::size_t N, class I = Interval>
class IntervalJet {
 public:
  using Derivatives = std::array<I, N>;

  IntervalJet(double v = 0.0) : v_(v) {}  // NOLINT: constants convert implicitly
  IntervalJet(const I& v) : v_(v) {}      // NOLINT: a constant interval
  IntervalJet(const I& v, const Derivatives& d) : v_(v), d_(d) {}
  /// Variable number `i` of N over the interval `v`: derivative 1 in direction i.
  static IntervalJet variable(const I& v, std::size_t i) {
    IntervalJet x(v);
    x.d_.at(i) = I(1.0);
    return x;
  }

  const I& value() const { return v_; }
  const Derivatives& derivatives() const { return d_; }
  const I& derivative(std::size_t i) const { return d_.at(i); }
  /// Every derivative is exactly 0 (a constant).
  bool is_constant() const {
    for (const I& d : d_) {
      if (!(d.lo() == 0.0 && d.hi() == 0.0)) return false;
    }
    return true;
  }

  friend IntervalJet operator+(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r(a.v_ + b.v_);
    for (std::size_t i = 0; i < N; ++i) r.d_[i] = a.d_[i] + b.d_[i];
    return r;
  }
  friend IntervalJet operator-(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r(a.v_ - b.v_);
    for (std::size_t i = 0; i < N; ++i) r.d_[i] = a.d_[i] - b.d_[i];
    return r;
  }
  friend IntervalJet operator-(const IntervalJet& a) {
    IntervalJet r(-a.v_);
    for (std::size_t i = 0; i < N; ++i) r.d_[i] = -a.d_[i];
    return r;
  }
  friend IntervalJet operator+(const IntervalJet& a) { return a; }
  /// (ab)' = a'·b + a·b'.
  friend IntervalJet operator*(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r(a.v_ * b.v_);
    for (std::size_t i = 0; i < N; ++i) r.d_[i] = a.d_[i] * b.v_ + a.v_ * b.d_[i];
    return r;
  }
  /// (a/b)' = (a' - (a/b)·b')/b; throws qc::NumericalFailure when b's value contains 0.
  friend IntervalJet operator/(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r(a.v_ / b.v_);
    for (std::size_t i = 0; i < N; ++i) r.d_[i] = (a.d_[i] - r.v_ * b.d_[i]) / b.v_;
    return r;
  }
  IntervalJet& operator+=(const IntervalJet& b) { return *this = *this + b; }
  IntervalJet& operator-=(const IntervalJet& b) { return *this = *this - b; }
  IntervalJet& operator*=(const IntervalJet& b) { return *this = *this * b; }
  IntervalJet& operator/=(const IntervalJet& b) { return *this = *this / b; }

 private:
  I v_;
  Derivatives d_{};
};

/// sqrt(x)' = x'/(2·sqrt x); throws qc::NumericalFailure when x's value contains 0.
template <std::size_t N, class I>
IntervalJet<N, I> sqrt(const IntervalJet<N, I>& x) {
  const I s = sqrt(x.value());
  typename IntervalJet<N, I>::Derivatives d;
  for (std::size_t i = 0; i < N; ++i) d[i] = x.derivative(i) / (I(2.0) * s);
  return IntervalJet<N, I>(s, d);
}

/// sin(x)' = cos(x)·x'.
template <std::size_t N, class I>
IntervalJet<N, I> sin(const IntervalJet<N, I>& x) {
  const I c = cos(x.value());
  typename IntervalJet<N, I>::Derivatives d;
  for (std::size_t i = 0; i < N; ++i) d[i] = c * x.derivative(i);
  return IntervalJet<N, I>(sin(x.value()), d);
}

/// cos(x)' = -sin(x)·x'.
template <std::size_t N, class I>
IntervalJet<N, I> cos(const IntervalJet<N, I>& x) {
  const I s = sin(x.value());
  typename IntervalJet<N, I>::Derivatives d;
  for (std::size_t i = 0; i < N; ++i) d[i] = -(s * x.derivative(i));
  return IntervalJet<N, I>(cos(x.value()), d);
}

/// x² with the value by qc::square (no dependency problem) and derivative 2x·x'.
template <std::size_t N, class I>
IntervalJet<N, I> square(const IntervalJet<N, I>& x) {
  typename IntervalJet<N, I>::Derivatives d;
  for (std::size_t i = 0; i < N; ++i) d[i] = I(2.0) * x.value() * x.derivative(i);
  return IntervalJet<N, I>(square(x.value()), d);
}

/// The value of a point jet; throws for a non-degenerate one (as qc::Interval does).
template <std::size_t N, class I>
struct ScalarTraits<IntervalJet<N, I>> {
  static double value(const IntervalJet<N, I>& x) { return value_of(x.value()); }
};

}  // namespace qc
