// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A closed interval [lo, hi] of doubles with outward rounding: the interval scalar of the
/// templated equations, for enclosures (certify/ builds on it). Every result encloses the exact
/// real result of the operation on every point of the operands.
///
/// Soundness argument (proofs/interval_soundness.md has the long form):
///  - +, -, ×, ÷ and sqrt are correctly rounded in IEEE 754 binary64 (round to nearest). Each
///    bound is computed in round-to-nearest together with its exact rounding error by an
///    error-free transformation: TwoSum for + and -, the fma residual a·b - p for ×, the fma
///    residual a - q·b for ÷ and x - r² for sqrt. A bound moves one ulp outward only when that
///    error is nonzero and points outward; an exact result stays exact (0 stays 0, square of a
///    symmetric interval has lo = 0, sqrt(square(3) + square(4)) is [5, 5]). The residuals are
///    themselves exact only without underflow: below kExactnessFloor the bound is widened by
///    one ulp unconditionally. A bound that overflows to ±∞ is replaced by ±DBL_MAX when it is
///    the inner bound (the exact value is finite).
///  - sin, cos, asin, atan, atan2, exp, log, log1p and pow(x, α) call glibc, which does not
///    promise correct rounding. Each bound is widened by kTranscendentalUlps = 4 ulp, except
///    at the points where the exact value is a known double (sin 0 = 0, exp 0 = 1, log 1 = 0,
///    ...). tests/core/interval_test.cc checks every one of these functions against MPFR
///    (correctly rounded) on >= 10^6 points each, hard cases included, and fails on any
///    enclosure that misses the exact value or is zero-width around an irrational one; the
///    largest error it observed is far below the 4 ulp (glibc documents <= 1-2 ulp).
///  - Monotone functions take their range from the images of the bounds. sin and cos add ±1
///    where an extremum k·π/2 may lie inside, decided with an enclosure of π/2, so an
///    operand's quadrant is never guessed; beyond |x| / (π/2) > 2^50 they return [-1, 1].
///  - sqrt, log, log1p, asin and pow(x, α) are evaluated on the intersection of the operand
///    with their domain (IEEE 1788's natural domain), and throw qc::NumericalFailure when that
///    intersection is empty: sqrt(x·x + y·y) of intervals whose product bounds dip below zero
///    by rounding works, the value of a truly undefined expression does not.
/// A piecewise function whose branch depends on its argument (fal) has its own interval
/// overload (model/fal.h); value_of() of a non-degenerate interval throws, so that no generic
/// code picks a branch from an interval silently.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"

namespace qc {

/// Outward widening of the results of libm functions, in ulps (see the file comment).
inline constexpr int kTranscendentalUlps = 4;

/// Below this magnitude the fma residuals of × and ÷ may underflow and stop being exact, so a
/// bound there is widened by one ulp without looking at its residual (2^-960 keeps the
/// products of the operands' exponents above the subnormal range with margin).
inline constexpr double kExactnessFloor = 0x1p-960;

namespace interval_detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kMax = std::numeric_limits<double>::max();
/// The next double towards +∞ / -∞: std::nextafter(x, ±∞) bit for bit (NaN and the infinity in
/// the direction of travel stay; ±0 goes to ±denorm_min), inline on the bit pattern because
/// every rounded bound of the interval arithmetic calls it.
inline double next_up(double x) {
  if (!(x < kInf)) return x;  // +∞ and NaN
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>(x > 0.0 ? bits + 1 : bits - 1);
}
inline double next_down(double x) {
  if (x != x) return x;
  return -next_up(-x);
}
/// x moved `n` ulps towards -∞ / +∞.
inline double down_ulps(double x, int n) {
  for (int i = 0; i < n; ++i) x = next_down(x);
  return x;
}
inline double up_ulps(double x, int n) {
  for (int i = 0; i < n; ++i) x = next_up(x);
  return x;
}
/// A rounded-to-nearest bound `r` of a finite exact value whose rounding error `err` (exact
/// minus rounded) is known: the largest double <= exact / the smallest >= exact.
inline double lower_from(double r, double err) {
  if (r == kInf) return kMax;  // overflowed: the exact value is finite, > DBL_MAX
  return err < 0.0 ? next_down(r) : r;
}
inline double upper_from(double r, double err) {
  if (r == -kInf) return -kMax;
  return err > 0.0 ? next_up(r) : r;
}
/// a + b rounded down / up (TwoSum gives the exact error; addition never loses it to
/// underflow).
inline double add_down(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return std::isfinite(a) && std::isfinite(b) ? lower_from(s, 0.0) : s;
  const double bb = s - a;
  const double err = (a - (s - bb)) + (b - bb);
  return lower_from(s, err);
}
inline double add_up(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return std::isfinite(a) && std::isfinite(b) ? upper_from(s, 0.0) : s;
  const double bb = s - a;
  const double err = (a - (s - bb)) + (b - bb);
  return upper_from(s, err);
}
/// a · b rounded down / up; 0 · ∞ = 0 (the interval convention for unbounded operands).
inline double mul_down(double a, double b) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  if (std::isinf(a) || std::isinf(b)) return p;
  if (std::isinf(p)) return lower_from(p, 0.0);
  if (std::fabs(p) < kExactnessFloor) return next_down(p);
  return lower_from(p, std::fma(a, b, -p));
}
inline double mul_up(double a, double b) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  if (std::isinf(a) || std::isinf(b)) return p;
  if (std::isinf(p)) return upper_from(p, 0.0);
  if (std::fabs(p) < kExactnessFloor) return next_up(p);
  return upper_from(p, std::fma(a, b, -p));
}
/// a / b rounded down / up for b != 0: q + r/b is exact with r = a - q·b (fma, exact without
/// underflow), so the exact quotient exceeds q iff r and b have the same sign.
inline double div_err_sign(double a, double b, double q) {
  const double r = std::fma(-q, b, a);
  if (r == 0.0) return 0.0;
  return (r > 0.0) == (b > 0.0) ? 1.0 : -1.0;
}
inline double div_down(double a, double b) {
  if (a == 0.0) return 0.0;
  const double q = a / b;
  if (std::isinf(a) || std::isinf(b)) return q;
  if (std::isinf(q)) return lower_from(q, 0.0);
  if (std::fabs(a) < kExactnessFloor || std::fabs(q) < kExactnessFloor) return next_down(q);
  return lower_from(q, div_err_sign(a, b, q));
}
inline double div_up(double a, double b) {
  if (a == 0.0) return 0.0;
  const double q = a / b;
  if (std::isinf(a) || std::isinf(b)) return q;
  if (std::isinf(q)) return upper_from(q, 0.0);
  if (std::fabs(a) < kExactnessFloor || std::fabs(q) < kExactnessFloor) return next_up(q);
  return upper_from(q, div_err_sign(a, b, q));
}
/// sqrt(x) rounded down / up for x >= 0: x - r² (fma) is exact without underflow.
inline double sqrt_down(double x) {
  const double r = std::sqrt(x);
  if (x == 0.0 || std::isinf(x)) return r;
  if (x < kExactnessFloor) return next_down(r);
  return std::fma(-r, r, x) < 0.0 ? next_down(r) : r;
}
inline double sqrt_up(double x) {
  const double r = std::sqrt(x);
  if (x == 0.0 || std::isinf(x)) return r;
  if (x < kExactnessFloor) return next_up(r);
  return std::fma(-r, r, x) > 0.0 ? next_up(r) : r;
}
}  // namespace interval_detail

/// A closed interval of doubles; see the file comment for what each operation guarantees.
class Interval {
 public:
  Interval(double v = 0.0) : lo_(v), hi_(v) {  // NOLINT: a point converts implicitly
    if (std::isnan(v)) throw InvalidInput("Interval of NaN");
  }
  /// [lo, hi]; throws qc::InvalidInput unless lo <= hi (NaN included).
  Interval(double lo, double hi);
  /// [-∞, +∞].
  static Interval whole() { return Interval(-interval_detail::kInf, interval_detail::kInf); }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  /// A double inside the interval, the midpoint up to rounding (0 for whole()).
  double mid() const;
  /// An upper bound of max(mid - lo, hi - mid): [mid ± rad] contains the interval.
  double rad() const;
  /// hi - lo rounded up.
  double width() const { return interval_detail::add_up(hi_, -lo_); }
  double mag() const { return std::max(std::fabs(lo_), std::fabs(hi_)); }
  bool contains(double x) const { return lo_ <= x && x <= hi_; }
  bool contains(const Interval& x) const { return lo_ <= x.lo_ && x.hi_ <= hi_; }
  /// x lies in the interior (strictly inside both bounds).
  bool interior_contains(const Interval& x) const { return lo_ < x.lo_ && x.hi_ < hi_; }
  bool degenerate() const { return lo_ == hi_; }
  bool is_bounded() const { return std::isfinite(lo_) && std::isfinite(hi_); }

  /// [down(lo), up(hi)]: widens by `ulps` units in the last place.
  static Interval outward(double lo, double hi, int ulps = 1) {
    return Interval(interval_detail::down_ulps(lo, ulps), interval_detail::up_ulps(hi, ulps));
  }
  /// [lo, hi] without the check (bounds known to be ordered).
  static Interval unchecked(double lo, double hi) {
    Interval r;
    r.lo_ = lo;
    r.hi_ = hi;
    return r;
  }

  friend Interval operator+(const Interval& a, const Interval& b) {
    return unchecked(interval_detail::add_down(a.lo_, b.lo_),
                     interval_detail::add_up(a.hi_, b.hi_));
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    return unchecked(interval_detail::add_down(a.lo_, -b.hi_),
                     interval_detail::add_up(a.hi_, -b.lo_));
  }
  friend Interval operator-(const Interval& a) { return unchecked(-a.hi_, -a.lo_); }
  friend Interval operator+(const Interval& a) { return a; }
  friend Interval operator*(const Interval& a, const Interval& b);
  /// Throws qc::NumericalFailure when b contains 0.
  friend Interval operator/(const Interval& a, const Interval& b);
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }
  Interval& operator/=(const Interval& b) { return *this = *this / b; }
  friend bool operator==(const Interval& a, const Interval& b) = default;

 private:
  double lo_, hi_;
};

/// An enclosure of π: [double(π), next double] (double(π) < π; tested against MPFR).
inline Interval pi_interval() { return Interval::unchecked(kPi, interval_detail::next_up(kPi)); }

/// The smallest interval containing both.
inline Interval hull(const Interval& a, const Interval& b) {
  return Interval::unchecked(std::min(a.lo(), b.lo()), std::max(a.hi(), b.hi()));
}
/// a ∩ b, or nothing when they are disjoint.
inline std::optional<Interval> intersect(const Interval& a, const Interval& b) {
  const double lo = std::max(a.lo(), b.lo()), hi = std::min(a.hi(), b.hi());
  if (lo > hi) return std::nullopt;
  return Interval::unchecked(lo, hi);
}
/// a ⊆ b.
inline bool is_subset(const Interval& a, const Interval& b) { return b.contains(a); }
/// Every point of a is <= every point of b (a.hi <= b.lo).
inline bool certainly_le(const Interval& a, const Interval& b) { return a.hi() <= b.lo(); }
inline bool certainly_lt(const Interval& a, const Interval& b) { return a.hi() < b.lo(); }
/// The two halves [lo, m] and [m, hi] at m = x.mid(); they share m.
inline std::pair<Interval, Interval> bisect(const Interval& x) {
  const double m = x.mid();
  return {Interval::unchecked(x.lo(), m), Interval::unchecked(m, x.hi())};
}
/// The lower / upper bound as a point interval (used by the monotone interval overloads).
inline Interval lower_point(const Interval& x) { return Interval::unchecked(x.lo(), x.lo()); }
inline Interval upper_point(const Interval& x) { return Interval::unchecked(x.hi(), x.hi()); }

inline Interval abs(const Interval& x) {
  if (x.lo() >= 0.0) return x;
  if (x.hi() <= 0.0) return -x;
  return Interval::unchecked(0.0, std::max(-x.lo(), x.hi()));
}

/// x² without the dependency problem of x·x: an interval containing 0 gives [0, max²], with
/// lo exactly 0.
inline Interval square(const Interval& x) {
  const Interval a = abs(x);
  return Interval::unchecked(interval_detail::mul_down(a.lo(), a.lo()),
                             interval_detail::mul_up(a.hi(), a.hi()));
}

inline Interval min(const Interval& a, const Interval& b) {
  return Interval::unchecked(std::min(a.lo(), b.lo()), std::min(a.hi(), b.hi()));
}
inline Interval max(const Interval& a, const Interval& b) {
  return Interval::unchecked(std::max(a.lo(), b.lo()), std::max(a.hi(), b.hi()));
}

/// sqrt on x ∩ [0, ∞), correctly rounded bounds (exact stays exact). Throws
/// qc::NumericalFailure when x < 0 entirely.
Interval sqrt(const Interval& x);
/// x^n by repeated directed multiplication (exact stays exact); n < 0 divides (throws when x
/// contains 0).
Interval pow(const Interval& x, int n);
/// x^α on x ∩ [0, ∞) (monotone in x); the fal exponents α in (0, 1] and 1 - α included.
/// 0^α is +∞ for α < 0. Throws qc::NumericalFailure when x < 0 entirely.
Interval pow(const Interval& x, double alpha);
Interval exp(const Interval& x);
/// log on x ∩ [0, ∞) (log 0 = -∞); throws when x < 0 entirely.
Interval log(const Interval& x);
/// log1p on x ∩ [-1, ∞); throws when x < -1 entirely.
Interval log1p(const Interval& x);
Interval sin(const Interval& x);
Interval cos(const Interval& x);
/// asin on x ∩ [-1, 1]; throws when they are disjoint.
Interval asin(const Interval& x);
/// atan is increasing: [atan(lo), atan(hi)], widened, within [-π/2, π/2].
Interval atan(const Interval& x);
/// The range of atan2(y, x) over the box: from the corners when the box neither contains the
/// origin nor meets the branch cut {x < 0, y = 0} from below; [-π, π] otherwise.
Interval atan2(const Interval& y, const Interval& x);

/// Marks the interval scalars: the piecewise functions of the model (fal) pick their interval
/// overloads for these.
template <>
inline constexpr bool kIsIntervalScalar<Interval> = true;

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
