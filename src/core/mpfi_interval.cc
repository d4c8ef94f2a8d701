// SPDX-License-Identifier: MIT
#include "quadcert/core/mpfi_interval.h"

#include <algorithm>
#include <limits>
#include <string>

#include "quadcert/core/error.h"

namespace qc {

void release_mpfr_thread_caches() {
  mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE);
  mpfr_free_pool();
}

namespace {

/// MPFR's smallest precision.
constexpr long kMinPrecisionBits = 2;

mpfr_srcptr left(const MpfiInterval& x) { return &x.get()->left; }
mpfr_srcptr right(const MpfiInterval& x) { return &x.get()->right; }

long joint_precision(const MpfiInterval& a, const MpfiInterval& b) {
  return std::max(a.precision(), b.precision());
}

template <class F>
MpfiInterval unary(const MpfiInterval& x, F f) {
  MpfiInterval r = MpfiInterval::with_precision(x.precision());
  f(r.get(), x.get());
  return r;
}

template <class F>
MpfiInterval binary(const MpfiInterval& a, const MpfiInterval& b, F f) {
  MpfiInterval r = MpfiInterval::with_precision(joint_precision(a, b));
  f(r.get(), a.get(), b.get());
  return r;
}

/// x ∩ [lo, hi] (the natural domain of `what`), throwing when empty.
MpfiInterval restrict_to(const MpfiInterval& x, double lo, double hi, const char* what) {
  MpfiInterval domain(lo, hi, x.precision());
  MpfiInterval r = MpfiInterval::with_precision(x.precision());
  mpfi_intersect(r.get(), x.get(), domain.get());
  if (mpfi_is_empty(r.get())) {
    throw NumericalFailure(std::string("MpfiInterval ") + what + " of [" + std::to_string(x.lo()) +
                           ", " + std::to_string(x.hi()) + "]: outside the domain");
  }
  return r;
}

/// [f(lo) rounded down, f(hi) rounded up] from MPFR for an increasing f of the bounds.
template <class F>
MpfiInterval increasing_bounds(const MpfiInterval& x, mpfr_srcptr at_lo, mpfr_srcptr at_hi, F f) {
  MpfiInterval r = MpfiInterval::with_precision(x.precision());
  f(&r.get()->left, at_lo, MPFR_RNDD);
  f(&r.get()->right, at_hi, MPFR_RNDU);
  return r;
}

}  // namespace

MpfiInterval::MpfiInterval(NoInit, long precision_bits) {
  mpfi_init2(v_, static_cast<mpfr_prec_t>(std::max(precision_bits, kMinPrecisionBits)));
}

MpfiInterval MpfiInterval::with_precision(long precision_bits) {
  return MpfiInterval(NoInit{}, precision_bits);
}

MpfiInterval::MpfiInterval(double v) : MpfiInterval(NoInit{}, kDoublePrecisionBits) {
  if (v != v) throw InvalidInput("MpfiInterval of NaN");
  mpfi_set_d(v_, v);
}

MpfiInterval::MpfiInterval(double lo, double hi, long precision_bits)
    : MpfiInterval(NoInit{}, precision_bits) {
  if (!(lo <= hi)) {
    throw InvalidInput("MpfiInterval [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "]: must have lo <= hi");
  }
  if (precision_bits < kMinPrecisionBits) {
    throw InvalidInput("MpfiInterval precision " + std::to_string(precision_bits) +
                       " bits: must be >= 2");
  }
  mpfi_interv_d(v_, lo, hi);
}

MpfiInterval::MpfiInterval(const Interval& x, long precision_bits)
    : MpfiInterval(x.lo(), x.hi(), precision_bits) {}

MpfiInterval::MpfiInterval(const MpfiInterval& other) : MpfiInterval(NoInit{}, other.precision()) {
  mpfi_set(v_, other.v_);
}
MpfiInterval::MpfiInterval(MpfiInterval&& other) noexcept
    : MpfiInterval(NoInit{}, kDoublePrecisionBits) {
  mpfi_swap(v_, other.v_);
}
MpfiInterval& MpfiInterval::operator=(const MpfiInterval& other) {
  if (this != &other) {
    mpfi_set_prec(v_, mpfi_get_prec(other.v_));
    mpfi_set(v_, other.v_);
  }
  return *this;
}
MpfiInterval& MpfiInterval::operator=(MpfiInterval&& other) noexcept {
  mpfi_swap(v_, other.v_);
  return *this;
}
MpfiInterval::~MpfiInterval() { mpfi_clear(v_); }

double MpfiInterval::lo() const { return mpfr_get_d(&v_->left, MPFR_RNDD); }
double MpfiInterval::hi() const { return mpfr_get_d(&v_->right, MPFR_RNDU); }
double MpfiInterval::mid() const {
  mpfr_t m;
  mpfr_init2(m, mpfi_get_prec(v_) + 1);
  mpfi_mid(m, v_);
  const double d = mpfr_get_d(m, MPFR_RNDN);
  mpfr_clear(m);
  return d;
}
bool MpfiInterval::degenerate() const { return mpfr_equal_p(&v_->left, &v_->right) != 0; }

MpfiInterval operator+(const MpfiInterval& a, const MpfiInterval& b) {
  return binary(a, b, mpfi_add);
}
MpfiInterval operator-(const MpfiInterval& a, const MpfiInterval& b) {
  return binary(a, b, mpfi_sub);
}
MpfiInterval operator*(const MpfiInterval& a, const MpfiInterval& b) {
  return binary(a, b, mpfi_mul);
}
MpfiInterval operator/(const MpfiInterval& a, const MpfiInterval& b) {
  if (mpfi_has_zero(b.v_)) {
    throw NumericalFailure("MpfiInterval division by an interval containing zero");
  }
  return binary(a, b, mpfi_div);
}
MpfiInterval operator-(const MpfiInterval& a) { return unary(a, mpfi_neg); }

MpfiInterval hull(const MpfiInterval& a, const MpfiInterval& b) { return binary(a, b, mpfi_union); }
bool certainly_le(const MpfiInterval& a, const MpfiInterval& b) {
  return mpfr_lessequal_p(right(a), left(b)) != 0;
}
bool certainly_lt(const MpfiInterval& a, const MpfiInterval& b) {
  return mpfr_less_p(right(a), left(b)) != 0;
}
MpfiInterval lower_point(const MpfiInterval& x) {
  MpfiInterval r = MpfiInterval::with_precision(x.precision());
  mpfi_interv_fr(r.get(), left(x), left(x));
  return r;
}
MpfiInterval upper_point(const MpfiInterval& x) {
  MpfiInterval r = MpfiInterval::with_precision(x.precision());
  mpfi_interv_fr(r.get(), right(x), right(x));
  return r;
}

MpfiInterval abs(const MpfiInterval& x) { return unary(x, mpfi_abs); }
MpfiInterval square(const MpfiInterval& x) { return unary(x, mpfi_sqr); }
MpfiInterval min(const MpfiInterval& a, const MpfiInterval& b) {
  MpfiInterval r = MpfiInterval::with_precision(joint_precision(a, b));
  mpfr_min(&r.get()->left, left(a), left(b), MPFR_RNDD);
  mpfr_min(&r.get()->right, right(a), right(b), MPFR_RNDU);
  return r;
}
MpfiInterval max(const MpfiInterval& a, const MpfiInterval& b) {
  MpfiInterval r = MpfiInterval::with_precision(joint_precision(a, b));
  mpfr_max(&r.get()->left, left(a), left(b), MPFR_RNDD);
  mpfr_max(&r.get()->right, right(a), right(b), MPFR_RNDU);
  return r;
}

MpfiInterval sqrt(const MpfiInterval& x) {
  return unary(restrict_to(x, 0.0, std::numeric_limits<double>::infinity(), "sqrt"), mpfi_sqrt);
}

MpfiInterval pow(const MpfiInterval& x, int n) {
  if (n == 0) return MpfiInterval(1.0);
  if (n < 0) return MpfiInterval(1.0) / pow(x, -n);
  const MpfiInterval base = n % 2 == 0 ? abs(x) : x;  // even: of |x|; odd: increasing
  return increasing_bounds(
      base, left(base), right(base),
      [n](mpfr_ptr r, mpfr_srcptr v, mpfr_rnd_t rnd) { mpfr_pow_si(r, v, n, rnd); });
}

MpfiInterval pow(const MpfiInterval& x, double alpha) {
  const double inf = std::numeric_limits<double>::infinity();
  const MpfiInterval d = restrict_to(x, 0.0, inf, "pow");
  mpfr_t a;
  mpfr_init2(a, MpfiInterval::kDoublePrecisionBits);
  mpfr_set_d(a, alpha, MPFR_RNDN);  // exact
  auto f = [&a](mpfr_ptr r, mpfr_srcptr v, mpfr_rnd_t rnd) { mpfr_pow(r, v, a, rnd); };
  MpfiInterval r = alpha >= 0.0 ? increasing_bounds(d, left(d), right(d), f)
                                : increasing_bounds(d, right(d), left(d), f);
  mpfr_clear(a);
  return r;
}

MpfiInterval exp(const MpfiInterval& x) { return unary(x, mpfi_exp); }
MpfiInterval log(const MpfiInterval& x) {
  return unary(restrict_to(x, 0.0, std::numeric_limits<double>::infinity(), "log"), mpfi_log);
}
MpfiInterval log1p(const MpfiInterval& x) {
  return unary(restrict_to(x, -1.0, std::numeric_limits<double>::infinity(), "log1p"), mpfi_log1p);
}
MpfiInterval sin(const MpfiInterval& x) { return unary(x, mpfi_sin); }
MpfiInterval cos(const MpfiInterval& x) { return unary(x, mpfi_cos); }
MpfiInterval asin(const MpfiInterval& x) {
  return unary(restrict_to(x, -1.0, 1.0, "asin"), mpfi_asin);
}
MpfiInterval atan(const MpfiInterval& x) { return unary(x, mpfi_atan); }
MpfiInterval atan2(const MpfiInterval& y, const MpfiInterval& x) {
  return binary(y, x, mpfi_atan2);
}

double ScalarTraits<MpfiInterval>::value(const MpfiInterval& x) {
  if (!x.degenerate()) {
    throw NumericalFailure(
        "value_of(MpfiInterval): a piecewise function without an interval overload was called "
        "on a non-degenerate interval");
  }
  return mpfr_get_d(&x.get()->left, MPFR_RNDN);
}

}  // namespace qc
