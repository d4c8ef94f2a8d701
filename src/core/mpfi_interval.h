// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// qc::MpfiInterval: an interval of MPFR numbers (MPFI, libmpfi-dev) with a settable precision,
/// the higher-precision twin of qc::Interval. It has Interval's operators and functions, so
/// the same templated equations evaluate on it; MPFI computes every bound with MPFR's correct
/// rounding, outward. Used to recheck enclosures (gain-region's --recheck) and as the
/// reference of the tests.
///
/// Precision: each value carries its own, in bits. A double converts to a point of 53 bits
/// (exact); a binary operation gives a result of the larger of its operands' precisions, so a
/// computation whose inputs are made with `MpfiInterval(x, bits)` runs at `bits` throughout.
/// Conversion to qc::Interval rounds the bounds outward.

#include <mpfi.h>

#include <utility>

#include "quadcert/core/interval.h"
#include "quadcert/core/scalar.h"

namespace qc {

class MpfiInterval {
 public:
  /// The precision of a converted double: every double is exact in 53 bits.
  static constexpr long kDoublePrecisionBits = 53;

  MpfiInterval(double v = 0.0);  // NOLINT: a point converts implicitly, like Interval
  /// [lo, hi] at `precision_bits` (>= 2); throws qc::InvalidInput unless lo <= hi.
  MpfiInterval(double lo, double hi, long precision_bits);
  /// x at `precision_bits` (exact: x's bounds are doubles).
  MpfiInterval(const Interval& x, long precision_bits);
  MpfiInterval(const MpfiInterval& other);
  MpfiInterval(MpfiInterval&& other) noexcept;
  MpfiInterval& operator=(const MpfiInterval& other);
  MpfiInterval& operator=(MpfiInterval&& other) noexcept;
  ~MpfiInterval();

  long precision() const { return static_cast<long>(mpfi_get_prec(v_)); }
  /// The bounds rounded outward to doubles.
  double lo() const;
  double hi() const;
  /// The midpoint rounded to nearest.
  double mid() const;
  /// The enclosing qc::Interval (bounds rounded outward).
  Interval to_interval() const { return Interval::unchecked(lo(), hi()); }
  bool degenerate() const;
  bool contains(double x) const { return mpfi_is_inside_d(x, v_) > 0; }
  bool contains(const MpfiInterval& x) const { return mpfi_is_inside(x.v_, v_) > 0; }

  /// The underlying MPFI value (for MPFI calls this class does not wrap).
  mpfi_srcptr get() const { return v_; }
  mpfi_ptr get() { return v_; }
  /// An uninitialised-value interval of `precision_bits` (set it through get()).
  static MpfiInterval with_precision(long precision_bits);

  friend MpfiInterval operator+(const MpfiInterval& a, const MpfiInterval& b);
  friend MpfiInterval operator-(const MpfiInterval& a, const MpfiInterval& b);
  friend MpfiInterval operator*(const MpfiInterval& a, const MpfiInterval& b);
  /// Throws qc::NumericalFailure when b contains 0.
  friend MpfiInterval operator/(const MpfiInterval& a, const MpfiInterval& b);
  friend MpfiInterval operator-(const MpfiInterval& a);
  MpfiInterval& operator+=(const MpfiInterval& b) { return *this = *this + b; }
  MpfiInterval& operator-=(const MpfiInterval& b) { return *this = *this - b; }
  MpfiInterval& operator*=(const MpfiInterval& b) { return *this = *this * b; }
  MpfiInterval& operator/=(const MpfiInterval& b) { return *this = *this / b; }

 private:
  struct NoInit {};
  MpfiInterval(NoInit, long precision_bits);
  mpfi_t v_;
};

/// Frees MPFR's per-thread caches (constants such as π at the precisions used, and its mpz
/// pool). MPFR keeps them in thread-local storage and never frees them for a thread that
/// exits, which LeakSanitizer rightly reports: a worker thread that evaluated MpfiInterval
/// calls this before it returns (or after each job).
void release_mpfr_thread_caches();

MpfiInterval hull(const MpfiInterval& a, const MpfiInterval& b);
bool certainly_le(const MpfiInterval& a, const MpfiInterval& b);
bool certainly_lt(const MpfiInterval& a, const MpfiInterval& b);
MpfiInterval lower_point(const MpfiInterval& x);
MpfiInterval upper_point(const MpfiInterval& x);

MpfiInterval abs(const MpfiInterval& x);
MpfiInterval square(const MpfiInterval& x);
MpfiInterval min(const MpfiInterval& a, const MpfiInterval& b);
MpfiInterval max(const MpfiInterval& a, const MpfiInterval& b);
/// sqrt, log, log1p, asin, pow(x, α) on the intersection with their domain, like qc::Interval;
/// they throw qc::NumericalFailure when it is empty.
MpfiInterval sqrt(const MpfiInterval& x);
MpfiInterval pow(const MpfiInterval& x, int n);
MpfiInterval pow(const MpfiInterval& x, double alpha);
MpfiInterval exp(const MpfiInterval& x);
MpfiInterval log(const MpfiInterval& x);
MpfiInterval log1p(const MpfiInterval& x);
MpfiInterval sin(const MpfiInterval& x);
MpfiInterval cos(const MpfiInterval& x);
MpfiInterval asin(const MpfiInterval& x);
MpfiInterval atan(const MpfiInterval& x);
/// MPFI's atan2 (its range over the box, [-π, π] around the origin and the cut).
MpfiInterval atan2(const MpfiInterval& y, const MpfiInterval& x);

template <>
inline constexpr bool kIsIntervalScalar<MpfiInterval> = true;

/// Only a point has a value (rounded to the nearest double); see ScalarTraits<Interval>.
template <>
struct ScalarTraits<MpfiInterval> {
  static double value(const MpfiInterval& x);
};

}  // namespace qc
