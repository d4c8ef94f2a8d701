// SPDX-License-Identifier: MIT
#include "quadcert/core/affine_form.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qc {

namespace {

constexpr double kUnitRoundoff = 0x1p-53;
constexpr double kSmallestSubnormal = std::numeric_limits<double>::denorm_min();

/// x rounded up to a double >= the exact value of the expression it came from (one ulp).
double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

/// An upper bound of the rounding of `count` operations whose exact terms have magnitudes
/// summing to at most `magnitude` (file comment of the header).
double rounding_bound(double magnitude, std::size_t count) {
  return up(up(AffineForm::kRoundingSlack * kUnitRoundoff * magnitude) +
            double(count + 1) * kSmallestSubnormal);
}

/// Σ|v| + extra, rounded up.
double magnitude(const std::vector<double>& v, double extra) {
  Interval s(extra);
  for (double x : v) s += Interval(std::fabs(x));
  return s.hi();
}

}  // namespace

AffineForm::AffineForm(const Interval& v) {
  if (!v.is_bounded()) throw NumericalFailure("AffineForm of an unbounded interval");
  c_ = v.mid();
  e_ = v.rad();
}

double AffineForm::radius() const { return magnitude(g_, e_); }

Interval AffineForm::range() const {
  const double r = radius();
  return Interval(c_) + Interval(-r, r);
}

bool AffineForm::is_point() const {
  if (e_ != 0.0) return false;
  return std::all_of(g_.begin(), g_.end(), [](double v) { return v == 0.0; });
}

AffineForm operator+(const AffineForm& a, const AffineForm& b) {
  AffineForm r;
  r.c_ = a.c_ + b.c_;
  r.g_.assign(std::max(a.g_.size(), b.g_.size()), 0.0);
  for (std::size_t j = 0; j < r.g_.size(); ++j) r.g_[j] = a.coefficient(j) + b.coefficient(j);
  // |fl(x + y) - (x + y)| <= u·|x + y| <= u·(|x| + |y|).
  const double terms = magnitude(a.g_, magnitude(b.g_, std::fabs(a.c_) + std::fabs(b.c_)));
  r.e_ = (Interval(a.e_) + Interval(b.e_) + Interval(rounding_bound(terms, r.g_.size()))).hi();
  return r;
}

AffineForm operator-(const AffineForm& a) {
  AffineForm r = a;
  r.c_ = -r.c_;
  for (double& g : r.g_) g = -g;
  return r;
}

AffineForm operator-(const AffineForm& a, const AffineForm& b) { return a + (-b); }

AffineForm operator*(const AffineForm& a, const AffineForm& b) {
  AffineForm r;
  r.c_ = a.c_ * b.c_;
  r.g_.assign(std::max(a.g_.size(), b.g_.size()), 0.0);
  for (std::size_t j = 0; j < r.g_.size(); ++j) {
    r.g_[j] = a.c_ * b.coefficient(j) + b.c_ * a.coefficient(j);
  }
  const double ca = std::fabs(a.c_), cb = std::fabs(b.c_);
  // The exact terms: |c_a c_b| and, per coefficient, |c_a g_b,j| + |c_b g_a,j|.
  const Interval terms = Interval(ca) * Interval(cb) +
                         Interval(ca) * Interval(magnitude(b.g_, 0.0)) +
                         Interval(cb) * Interval(magnitude(a.g_, 0.0));
  const Interval quadratic = Interval(a.radius()) * Interval(b.radius());
  r.e_ = (Interval(ca) * Interval(b.e_) + Interval(cb) * Interval(a.e_) + quadratic +
          Interval(rounding_bound(terms.hi(), 2 * r.g_.size())))
             .hi();
  return r;
}

AffineForm AffineForm::linearised(double alpha, const Interval& h_range) const {
  if (!h_range.is_bounded()) throw NumericalFailure("affine linearisation: unbounded remainder");
  AffineForm r;
  const double h_mid = h_range.mid();
  r.c_ = alpha * c_ + h_mid;
  r.g_.resize(g_.size());
  for (std::size_t j = 0; j < g_.size(); ++j) r.g_[j] = alpha * g_[j];
  const double a = std::fabs(alpha);
  const Interval terms =
      Interval(a) * Interval(magnitude(g_, std::fabs(c_))) + Interval(std::fabs(h_mid));
  r.e_ = (Interval(a) * Interval(e_) + Interval(h_range.rad()) +
          Interval(rounding_bound(terms.hi(), g_.size() + 1)))
             .hi();
  return r;
}

AffineForm AffineForm::apply(const Interval& f_at_centre, const Interval& slope) const {
  if (!slope.is_bounded() || !f_at_centre.is_bounded()) {
    throw NumericalFailure("affine linearisation: unbounded slope or value");
  }
  const double alpha = slope.mid();
  const Interval c(c_);
  const Interval h =
      (f_at_centre - Interval(alpha) * c) + (slope - Interval(alpha)) * (range() - c);
  return linearised(alpha, h);
}

AffineForm operator/(const AffineForm& a, const AffineForm& b) {
  const Interval y = b.range();
  if (y.contains(0.0)) throw NumericalFailure("affine division by a form whose range contains 0");
  if (b.is_point()) return a * AffineForm(Interval(1.0) / Interval(b.centre()));
  const AffineForm reciprocal =
      b.apply(Interval(1.0) / Interval(b.centre()), -(Interval(1.0) / square(y)));
  return a * reciprocal;
}

AffineForm sqrt(const AffineForm& x) {
  const Interval X = x.range();
  if (!(X.lo() > 0.0)) throw NumericalFailure("affine sqrt of a form whose range reaches 0");
  return x.apply(sqrt(Interval(x.centre())), Interval(1.0) / (Interval(2.0) * sqrt(X)));
}

AffineForm sin(const AffineForm& x) {
  if (x.is_point()) return AffineForm(sin(Interval(x.centre())));
  return x.apply(sin(Interval(x.centre())), cos(x.range()));
}

AffineForm cos(const AffineForm& x) {
  if (x.is_point()) return AffineForm(cos(Interval(x.centre())));
  return x.apply(cos(Interval(x.centre())), -sin(x.range()));
}

AffineForm atan(const AffineForm& x) {
  if (x.is_point()) return AffineForm(atan(Interval(x.centre())));
  return x.apply(atan(Interval(x.centre())), Interval(1.0) / (Interval(1.0) + square(x.range())));
}

AffineForm asin(const AffineForm& x) {
  const Interval one_minus = Interval(1.0) - square(x.range());
  if (!(one_minus.lo() > 0.0)) {
    throw NumericalFailure("affine asin of a form whose range reaches |x| = 1");
  }
  if (x.is_point()) return AffineForm(asin(Interval(x.centre())));
  return x.apply(asin(Interval(x.centre())), Interval(1.0) / sqrt(one_minus));
}

AffineForm atan2(const AffineForm& y, const AffineForm& x) {
  if (!(x.range().lo() > 0.0)) {
    throw NumericalFailure("affine atan2(y, x) needs x > 0 on the whole range");
  }
  return atan(y / x);
}

AffineForm square(const AffineForm& x) {
  // x² = c² + 2c·L + 2c·E + (L + E)², (L + E)² in [0, rad²].
  const double rad = x.radius();
  const Interval half_sq = Interval(rad) * Interval(rad) / Interval(2.0);
  AffineForm lin = x * AffineForm(2.0 * x.centre());  // 2c·x = 2c² + 2c·L + 2c·E (exact ×2)
  // x² = 2c·x - c² + (L + E)²: add -c² + rad²/2 ± rad²/2.
  const Interval shift =
      half_sq - Interval(x.centre()) * Interval(x.centre()) + Interval(-half_sq.hi(), half_sq.hi());
  return lin + AffineForm(shift);
}

AffineForm clamp(const AffineForm& x, double lo, double hi) {
  const Interval X = x.range();
  if (X.lo() >= lo && X.hi() <= hi) return x;
  if (X.hi() < lo) return AffineForm(lo);
  if (X.lo() > hi) return AffineForm(hi);
  const double at_centre = std::min(std::max(x.centre(), lo), hi);
  return x.apply(Interval(at_centre), Interval(0.0, 1.0));
}

}  // namespace qc
