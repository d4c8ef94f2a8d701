// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A closed interval [lo, hi] of doubles with outward rounding: the interval scalar of the
/// templated equations, for enclosures (the certification layer builds on it). Every result
/// encloses the exact real result of the operation on every point of the operands:
///  - +, -, ×, ÷ and sqrt are correctly rounded in IEEE 754 (error <= ½ ulp), so widening each
///    bound outward by one ulp is sound;
///  - atan, log1p come from the C library, whose error on glibc x86-64 is documented as at most
///    1-2 ulp; each bound is widened by kTranscendentalUlps = 4 ulp, and atan is monotone, so
///    its bounds are the images of the operand's bounds.
/// A piecewise function whose branch depends on its argument (fal) has its own interval
/// overload here; value_of() of a non-degenerate interval throws, so that no generic code picks
/// a branch from an interval silently.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/scalar.h"

namespace qc {

/// Outward widening of transcendental results, in ulps (see the file comment).
inline constexpr int kTranscendentalUlps = 4;

class Interval {
 public:
  Interval(double v = 0.0) : lo_(v), hi_(v) {}  // NOLINT: a point converts implicitly
  Interval(double lo, double hi) : lo_(lo), hi_(hi) {
    if (!(lo <= hi)) {
      throw InvalidInput("Interval [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "]: must have lo <= hi");
    }
  }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double mid() const { return 0.5 * (lo_ + hi_); }
  double width() const { return hi_ - lo_; }
  bool contains(double x) const { return lo_ <= x && x <= hi_; }
  bool degenerate() const { return lo_ == hi_; }

  /// [down(lo), up(hi)]: widens by `ulps` units in the last place.
  static Interval outward(double lo, double hi, int ulps = 1) {
    for (int i = 0; i < ulps; ++i) {
      lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
      hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
    }
    return Interval(lo, hi);
  }

  friend Interval operator+(const Interval& a, const Interval& b) {
    return outward(a.lo_ + b.lo_, a.hi_ + b.hi_);
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    return outward(a.lo_ - b.hi_, a.hi_ - b.lo_);
  }
  friend Interval operator-(const Interval& a) { return Interval(-a.hi_, -a.lo_); }
  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p[4] = {a.lo_ * b.lo_, a.lo_ * b.hi_, a.hi_ * b.lo_, a.hi_ * b.hi_};
    double lo = p[0], hi = p[0];
    for (double v : p) {
      lo = std::fmin(lo, v);
      hi = std::fmax(hi, v);
    }
    return outward(lo, hi);
  }
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.lo_ <= 0.0 && b.hi_ >= 0.0) {
      throw NumericalFailure("Interval division by an interval containing zero");
    }
    return a * outward(1.0 / b.hi_, 1.0 / b.lo_);
  }
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }

 private:
  double lo_, hi_;
};

/// atan is increasing: [atan(lo), atan(hi)], widened, and kept within [-π/2, π/2].
inline Interval atan(const Interval& x) {
  const Interval r = Interval::outward(std::atan(x.lo()), std::atan(x.hi()), kTranscendentalUlps);
  const double half_pi_up = std::nextafter(kPi / 2.0, 4.0);
  return Interval(std::fmax(r.lo(), -half_pi_up), std::fmin(r.hi(), half_pi_up));
}

/// log1p is increasing on (-1, ∞).
inline Interval log1p(const Interval& x) {
  if (!(x.lo() > -1.0)) throw NumericalFailure("Interval log1p of an argument <= -1");
  return Interval::outward(std::log1p(x.lo()), std::log1p(x.hi()), kTranscendentalUlps);
}

/// sqrt is increasing on [0, ∞) and correctly rounded.
inline Interval sqrt(const Interval& x) {
  if (x.lo() < 0.0) throw NumericalFailure("Interval sqrt of a negative argument");
  return Interval::outward(std::sqrt(x.lo()), std::sqrt(x.hi()));
}

inline Interval abs(const Interval& x) {
  if (x.lo() >= 0.0) return x;
  if (x.hi() <= 0.0) return -x;
  return Interval(0.0, std::fmax(-x.lo(), x.hi()));
}

/// x² without the dependency problem of x·x (an interval containing 0 gives [0, max²]).
inline Interval square(const Interval& x) {
  const Interval a = abs(x);
  return Interval::outward(a.lo() * a.lo(), a.hi() * a.hi());
}

/// fal is odd, continuous and non-decreasing (paper's Notations), so its range on [lo, hi] is
/// [fal(lo), fal(hi)]; both bounds are evaluated in double and widened.
Interval fal(const Interval& e, double alpha, double delta);

/// A branch cannot be chosen soundly from an interval: only a point interval has a value.
template <>
struct ScalarTraits<Interval> {
  static double value(const Interval& x) {
    if (!x.degenerate()) {
      throw NumericalFailure(
          "value_of(Interval): a piecewise function without an interval overload was called on "
          "a non-degenerate interval");
    }
    return x.lo();
  }
};

}  // namespace qc
