// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// qc::AffineForm: affine arithmetic (Comba and Stolfi 1993; de Figueiredo and Stolfi,
/// "Affine arithmetic: concepts and applications", Numerical Algorithms 37, 2004) over the
/// generators of a zonotope. A value is
///
///   x = c + Σ_j g_j·ε_j + [-e, e],   ε ∈ [-1, 1]^m shared by every value of one evaluation,
///
/// so that an equation evaluated on the forms of a zonotope's coordinates (AffineForm::of)
/// keeps every first-order correlation: x - x is exactly 0, and (ρ[k] - ρ[k-1])/T of two
/// correlated targets is as narrow as the targets' true difference. The private radius e
/// collects what is not affine in the ε: rounding, the quadratic part of products and the
/// linearisation remainders of the elementary functions. It never cancels (its terms are only
/// ever added in magnitude), so treating it as a fresh symbol of each value is sound.
///
/// Soundness of each operation, for every ε and every point of each value's private radius:
///  - Rounding: each coefficient is computed in double with round-to-nearest; the error of a
///    result r of one operation is at most u·|r| + η (u = 2^-53, η the smallest subnormal),
///    and of a sum or product of two roundings at most twice that; the forms add
///    kRoundingSlack·u·(|c| + Σ|g_j|) + (m + 1)·η per operation to e.
///  - x·y = c_x c_y + Σ (c_x g_y,j + c_y g_x,j) ε_j + R with |R| <= |c_x| e_y + |c_y| e_x +
///    rad(x)·rad(y) (rad = Σ|g| + e): the quadratic remainder's magnitude bound.
///  - A unary f with interval enclosures of f and f' (sqrt, sin, cos, atan, asin, 1/x, fal,
///    the clamp): f(x) = α·x + h(x) with α = mid f'(X) over the form's range X, and
///    h(X) ⊆ h(c) + (f'(X) - α)·(X - c) by the mean-value theorem (for the Lipschitz
///    piecewise-smooth fal and clamp with their almost-everywhere derivative, as in
///    model/fal_jet.h). The result is α·x + mid H ± rad H.
/// value_of() of a form that is not a point throws, as qc::Interval does.

#include <cstddef>
#include <string>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/scalar.h"

namespace qc {

class AffineForm {
 public:
  /// u·this bounds the rounding of one operation's result relative to its magnitude.
  static constexpr double kRoundingSlack = 4.0;

  AffineForm(double v = 0.0) : c_(v) {}  // NOLINT: constants convert implicitly
  /// An interval as an unknown constant: its midpoint and its radius as the private radius
  /// (not a shared symbol).
  AffineForm(const Interval& v);  // NOLINT: an unknown constant
  /// Coordinate `i` of the zonotope (centre, generators): c_i + Σ_j generators[j][i]·ε_j.
  template <class Array>
  static AffineForm of(double centre, const std::vector<Array>& generators, std::size_t i) {
    AffineForm x(centre);
    x.g_.resize(generators.size());
    for (std::size_t j = 0; j < generators.size(); ++j) x.g_[j] = generators[j][i];
    return x;
  }

  double centre() const { return c_; }
  /// The coefficient of ε_j (0 beyond the stored ones).
  double coefficient(std::size_t j) const { return j < g_.size() ? g_[j] : 0.0; }
  std::size_t symbols() const { return g_.size(); }
  double private_radius() const { return e_; }
  /// An upper bound of Σ|g_j| + e (rounded up).
  double radius() const;
  /// The range: an interval that contains every value of the form (rounded outward).
  Interval range() const;
  bool is_point() const;

  friend AffineForm operator+(const AffineForm& a, const AffineForm& b);
  friend AffineForm operator-(const AffineForm& a, const AffineForm& b);
  friend AffineForm operator-(const AffineForm& a);
  friend AffineForm operator+(const AffineForm& a) { return a; }
  friend AffineForm operator*(const AffineForm& a, const AffineForm& b);
  friend AffineForm operator/(const AffineForm& a, const AffineForm& b);
  AffineForm& operator+=(const AffineForm& b) { return *this = *this + b; }
  AffineForm& operator-=(const AffineForm& b) { return *this = *this - b; }
  AffineForm& operator*=(const AffineForm& b) { return *this = *this * b; }
  AffineForm& operator/=(const AffineForm& b) { return *this = *this / b; }

  /// α·x + mid(H) ± rad(H): the linearisation of a unary function (file comment), with
  /// `h_range` an enclosure of f(x) - α·x over the form's range. Used by the elementary
  /// functions; public so that a piecewise function of another layer (fal, the clamp) can
  /// linearise itself.
  AffineForm linearised(double alpha, const Interval& h_range) const;
  /// f(x) for f with enclosures `f_at` of f at the centre (f([c])) and `slope` of f' over
  /// the range: the mean-value linearisation with α = mid slope.
  AffineForm apply(const Interval& f_at_centre, const Interval& slope) const;

 private:
  double c_ = 0.0;
  std::vector<double> g_;
  double e_ = 0.0;
};

AffineForm sqrt(const AffineForm& x);  ///< throws qc::NumericalFailure if the range reaches 0
AffineForm sin(const AffineForm& x);
AffineForm cos(const AffineForm& x);
AffineForm atan(const AffineForm& x);
AffineForm asin(const AffineForm& x);  ///< throws qc::NumericalFailure if |range| reaches 1
/// atan2(y, x) for x > 0 on the whole range, as atan(y/x); throws qc::NumericalFailure where
/// the range of x reaches 0 or below (no branch cut is crossed there).
AffineForm atan2(const AffineForm& y, const AffineForm& x);
/// x² with the quadratic part's range [0, rad²] (no dependency problem).
AffineForm square(const AffineForm& x);
/// min(max(x, lo), hi) as a Lipschitz function with slope in [0, 1].
AffineForm clamp(const AffineForm& x, double lo, double hi);

/// The value of a point form; throws for one that is not a point.
template <>
struct ScalarTraits<AffineForm> {
  static double value(const AffineForm& x) {
    if (!x.is_point()) {
      throw InvalidInput("value_of: an affine form that is not a point has no single value");
    }
    return x.centre();
  }
};

}  // namespace qc
