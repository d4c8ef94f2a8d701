// SPDX-License-Identifier: MIT
// The soundness claim of core/interval.h for the functions it takes from glibc, SHOWN rather
// than assumed: every enclosure is checked against MPFR's correctly rounded value on
// kPointsPerFunction points per function (>= 10^6 in a normal build), hard cases included
// (arguments near multiples of π/2, huge and tiny arguments, asin near ±1, log near 1, atan2
// near the axes, the fal knee |e| = δ). A check fails when an enclosure misses the exact value,
// and so on any zero-width enclosure of a value that is not a double (an irrational one): MPFR's
// ternary value says whether the exact value is a double, and if not both doubles around it
// must be inside. proofs/interval_soundness.md quotes the numbers this test prints.
#include <gtest/gtest.h>
#include <mpfi.h>
#include <mpfr.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "quadcert/core/interval.h"
#include "quadcert/model/fal.h"

namespace qc {
namespace {

#ifdef QUADCERT_SANITIZED
// Under ASan/UBSan at -O1 the sweep is ~20× slower: fewer points, same generators.
constexpr int kPointsPerFunction = 20'000;
#else
constexpr int kPointsPerFunction = 1'000'000;
#endif
/// binary64's exponent range as MPFR counts it (subnormals down to 2^-1074).
constexpr mpfr_exp_t kDoubleEmin = -1073, kDoubleEmax = 1024;
constexpr mpfr_prec_t kDoublePrecision = 53;
/// Precision of the MPFI references of composite expressions (fal).
constexpr long kReferenceBits = 128;
/// Precision of the π the generators and the extremum check use (reduces 2^60·π/2 exactly).
constexpr mpfr_prec_t kPiBits = 400;
/// How many failing points a test prints before it stops listing them.
constexpr int kMaxReported = 10;

class IntervalSoundnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    saved_emin_ = mpfr_get_emin();
    saved_emax_ = mpfr_get_emax();
    mpfr_set_emin(kDoubleEmin);
    mpfr_set_emax(kDoubleEmax);
    mpfr_inits2(kDoublePrecision, x_, y_, r_, nullptr);
    mpfr_inits2(kPiBits, half_pi_, tmp_, nullptr);
    mpfr_const_pi(half_pi_, MPFR_RNDN);
    mpfr_div_ui(half_pi_, half_pi_, 2, MPFR_RNDN);
  }
  void TearDown() override {
    mpfr_clears(x_, y_, r_, half_pi_, tmp_, nullptr);
    mpfr_set_emin(saved_emin_);
    mpfr_set_emax(saved_emax_);
  }

  /// Checks that `e` encloses the exact value whose round-to-nearest double is in r_ with
  /// ternary `t` (after subnormalisation).
  template <class Describe>
  void check(const Describe& what, const Interval& e, int t) {
    t = mpfr_subnormalize(r_, t, MPFR_RNDN);
    const double d = mpfr_get_d(r_, MPFR_RNDN);
    const double inf = std::numeric_limits<double>::infinity();
    // The doubles just below and above the exact value (equal to d when it is exact).
    const double below = t > 0 ? std::nextafter(d, -inf) : d;
    const double above = t < 0 ? std::nextafter(d, inf) : d;
    const bool ok = e.lo() <= below && above <= e.hi() && (t == 0 || e.lo() < e.hi());
    ++checked_;
    if (!ok) {
      if (++failures_ <= kMaxReported) {
        ADD_FAILURE() << what() << ": enclosure [" << e.lo() << ", " << e.hi()
                      << "] misses the exact value, rounded " << d << " (ternary " << t << ")";
      }
    }
    // For the report: the fewest doubles between the exact value's neighbours and a bound
    // (4 ulp of widening minus libm's error, in steps), skipping bounds clamped to a range end.
    const auto clamped = [](double b) {
      return std::fabs(b) == 1.0 || std::fabs(b) == std::nextafter(kPi / 2.0, 4.0) ||
             std::fabs(b) == std::nextafter(kPi, 4.0) || b == 0.0 || !std::isfinite(b);
    };
    if (ok && t != 0) {
      if (!clamped(e.lo())) min_margin_ = std::min(min_margin_, ordered(below) - ordered(e.lo()));
      if (!clamped(e.hi())) min_margin_ = std::min(min_margin_, ordered(e.hi()) - ordered(above));
    }
  }
  /// The position of a double in the ordered sequence of doubles (a difference counts ulps).
  static std::int64_t ordered(double x) {
    std::int64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b < 0 ? -(b & 0x7fffffffffffffffLL) : b;
  }
  void finish(const char* name) {
    if (min_margin_ == std::numeric_limits<std::int64_t>::max()) {  // not measured (fal)
      std::printf("[ soundness ] %-8s %d points, %d misses\n", name, checked_, failures_);
    } else {
      std::printf("[ soundness ] %-8s %d points, %d misses, smallest margin %lld ulp\n", name,
                  checked_, failures_, static_cast<long long>(min_margin_));
    }
    EXPECT_EQ(failures_, 0) << name;
    EXPECT_GE(checked_, kPointsPerFunction) << name;
  }

  /// A random double of magnitude 10^[lo_exp, hi_exp] (log-uniform), random sign if `signed`.
  double log_uniform(double lo_exp, double hi_exp, bool any_sign) {
    const double m = std::pow(10.0, std::uniform_real_distribution<>(lo_exp, hi_exp)(rng_));
    return any_sign && coin() ? -m : m;
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  bool coin() { return std::bernoulli_distribution(0.5)(rng_); }
  int small_int(int lo, int hi) { return std::uniform_int_distribution<>(lo, hi)(rng_); }
  /// x moved by `k` ulps.
  static double ulps_away(double x, int k) {
    const double inf = std::numeric_limits<double>::infinity();
    for (; k > 0; --k) x = std::nextafter(x, inf);
    for (; k < 0; ++k) x = std::nextafter(x, -inf);
    return x;
  }
  /// The double nearest to j·π/2 (j may be huge), plus a few ulps.
  double near_half_pi_multiple(double j) {
    mpfr_mul_d(tmp_, half_pi_, j, MPFR_RNDN);
    return ulps_away(mpfr_get_d(tmp_, MPFR_RNDN), small_int(-3, 3));
  }
  double sin_cos_argument() {
    // Huge arguments cost MPFR a long reduction: 1 in 20 of them keeps the sweep fast.
    switch (small_int(0, 19)) {
      case 0:
        return log_uniform(-300.0, 300.0, true);
      case 1:
        return log_uniform(-310.0, -5.0, true);
      case 2:
      case 3:
      case 4:
      case 5:
      case 6:
      case 7:
        return near_half_pi_multiple(small_int(-1'000'000, 1'000'000));
      case 8:
      case 9:
        return near_half_pi_multiple(std::round(log_uniform(0.0, 17.0, true)));
      case 10:
      case 11:
        return uniform(-1e6, 1e6);
      default:
        return uniform(-10.0, 10.0);
    }
  }

  std::mt19937_64 rng_{20261215};
  mpfr_t x_, y_, r_;
  mpfr_t half_pi_, tmp_;  ///< π/2 to kPiBits, and a scratch value of that precision
  int checked_ = 0, failures_ = 0;
  std::int64_t min_margin_ = std::numeric_limits<std::int64_t>::max();

 private:
  mpfr_exp_t saved_emin_{}, saved_emax_{};
};

using MpfrUnary = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

#define QC_UNARY_SWEEP(NAME, MPFR_FN, GENERATOR)                                               \
  for (int i = 0; i < kPointsPerFunction; ++i) {                                               \
    const double x = (GENERATOR);                                                              \
    const Interval e = NAME(Interval(x));                                                      \
    mpfr_set_d(x_, x, MPFR_RNDN);                                                              \
    check([&] { return #NAME "(" + std::to_string(x) + ")"; }, e, MPFR_FN(r_, x_, MPFR_RNDN)); \
  }                                                                                            \
  finish(#NAME)

TEST_F(IntervalSoundnessTest, SinEnclosesMpfrNearMultiplesOfHalfPiAndEverywhere) {
  QC_UNARY_SWEEP(sin, mpfr_sin, sin_cos_argument());
}

TEST_F(IntervalSoundnessTest, CosEnclosesMpfrNearMultiplesOfHalfPiAndEverywhere) {
  QC_UNARY_SWEEP(cos, mpfr_cos, sin_cos_argument());
}

TEST_F(IntervalSoundnessTest, AtanEnclosesMpfrFromTinyToHuge) {
  QC_UNARY_SWEEP(atan, mpfr_atan, coin() ? log_uniform(-310.0, 308.0, true) : uniform(-5.0, 5.0));
}

TEST_F(IntervalSoundnessTest, AsinEnclosesMpfrNearPlusMinusOneAndZero) {
  QC_UNARY_SWEEP(asin, mpfr_asin,
                 coin() ? uniform(-1.0, 1.0)
                        : (coin() ? (coin() ? 1.0 : -1.0) * (1.0 - log_uniform(-16.5, -1.0, false))
                                  : log_uniform(-310.0, -1.0, true)));
}

TEST_F(IntervalSoundnessTest, ExpEnclosesMpfrUpToOverflowAndUnderflow) {
  QC_UNARY_SWEEP(exp, mpfr_exp, coin() ? uniform(-750.0, 712.0) : log_uniform(-310.0, 0.0, true));
}

TEST_F(IntervalSoundnessTest, LogEnclosesMpfrNearOneAndAcrossTheRange) {
  QC_UNARY_SWEEP(log, mpfr_log,
                 coin() ? log_uniform(-320.0, 308.0, false)
                        : 1.0 + (coin() ? 1.0 : -1.0) * log_uniform(-16.0, -1.0, false));
}

TEST_F(IntervalSoundnessTest, Log1pEnclosesMpfrNearMinusOneZeroAndHuge) {
  QC_UNARY_SWEEP(log1p, mpfr_log1p,
                 coin() ? log_uniform(-320.0, 308.0, false)
                        : (coin() ? -1.0 + log_uniform(-16.0, -0.01, false)
                                  : -log_uniform(-320.0, -0.01, false)));
}

TEST_F(IntervalSoundnessTest, Atan2EnclosesMpfrNearTheAxesAndTheCut) {
  for (int i = 0; i < kPointsPerFunction; ++i) {
    double y = log_uniform(-300.0, 300.0, true), x = log_uniform(-300.0, 300.0, true);
    if (small_int(0, 3) == 0) y = (coin() ? 1.0 : -1.0) * log_uniform(-320.0, -10.0, false);
    if (small_int(0, 3) == 0) x = uniform(-2.0, 2.0), y = uniform(-2.0, 2.0);
    const Interval e = atan2(Interval(y), Interval(x));
    mpfr_set_d(x_, x, MPFR_RNDN);
    mpfr_set_d(y_, y, MPFR_RNDN);
    check([&] { return "atan2(" + std::to_string(y) + ", " + std::to_string(x) + ")"; }, e,
          mpfr_atan2(r_, y_, x_, MPFR_RNDN));
  }
  finish("atan2");
}

TEST_F(IntervalSoundnessTest, PowEnclosesMpfrForTheFalExponents) {
  const double alphas[] = {0.25, 1.0 / 3.0, 0.75, 0.9, 2.0 / 3.0, 1.5, -0.5};
  mpfr_t a;
  mpfr_init2(a, kDoublePrecision);
  for (int i = 0; i < kPointsPerFunction; ++i) {
    const double alpha = alphas[small_int(0, 6)];
    const double x = coin() ? log_uniform(-300.0, 300.0, false) : uniform(0.0, 2.0);
    const Interval e = pow(Interval(x), alpha);
    mpfr_set_d(x_, x, MPFR_RNDN);
    mpfr_set_d(a, alpha, MPFR_RNDN);
    check([&] { return "pow(" + std::to_string(x) + ", " + std::to_string(alpha) + ")"; }, e,
          mpfr_pow(r_, x_, a, MPFR_RNDN));
  }
  mpfr_clear(a);
  finish("pow");
}

// fal(e, α, δ) = e / δ^(1-α) is two operations: its reference is an MPFR enclosure at
// kReferenceBits with directed roundings (the branch decided exactly, e and δ are doubles), and
// the double enclosure must contain it; a zero-width enclosure of an inexact value fails.
TEST_F(IntervalSoundnessTest, FalEnclosesMpfrAtTheKneeAndOnBothBranches) {
  const double alphas[] = {0.25, 0.5, 0.75, 1.0 / 3.0, 1.0};
  mpfr_t a, t, lo, hi;
  mpfr_inits2(kReferenceBits, a, t, lo, hi, nullptr);
  for (int i = 0; i < kPointsPerFunction; ++i) {
    const double alpha = alphas[small_int(0, 4)];
    const double delta = small_int(0, 9) == 0 ? 0.0 : log_uniform(-4.0, 0.0, false);
    double e = coin() ? ulps_away(delta, small_int(-4, 4)) : log_uniform(-6.0, 1.0, false);
    if (coin()) e = -e;
    const Interval enc = fal(Interval(e), alpha, delta);
    const double m = std::fabs(e);
    if (m <= delta && delta > 0.0) {  // e / δ^(1-α): [e/t_hi, e/t_lo] for e >= 0, t = δ^(1-α)
      mpfr_set_d(a, 1.0 - alpha, MPFR_RNDN);  // exact: 1 - α of these α is a double
      mpfr_set_d(t, delta, MPFR_RNDN);
      mpfr_pow(lo, t, a, MPFR_RNDU);
      mpfr_pow(hi, t, a, MPFR_RNDD);
      mpfr_set_d(t, m, MPFR_RNDN);
      mpfr_div(lo, t, lo, MPFR_RNDD);
      mpfr_div(hi, t, hi, MPFR_RNDU);
    } else if (m > delta) {  // |e|^α
      mpfr_set_d(a, alpha, MPFR_RNDN);
      mpfr_set_d(t, m, MPFR_RNDN);
      mpfr_pow(lo, t, a, MPFR_RNDD);
      mpfr_pow(hi, t, a, MPFR_RNDU);
    } else {  // e = 0 = δ
      mpfr_set_zero(lo, 1);
      mpfr_set_zero(hi, 1);
    }
    if (e < 0.0) {  // odd: [-hi, -lo]
      mpfr_swap(lo, hi);
      mpfr_neg(lo, lo, MPFR_RNDN);
      mpfr_neg(hi, hi, MPFR_RNDN);
    }
    ++checked_;
    const bool exact = mpfr_equal_p(lo, hi) != 0;
    const bool ok = mpfr_cmp_d(lo, enc.lo()) >= 0 && mpfr_cmp_d(hi, enc.hi()) <= 0 &&
                    (exact || enc.lo() < enc.hi());
    if (!ok && ++failures_ <= kMaxReported) {
      ADD_FAILURE() << "fal(" << e << ", " << alpha << ", " << delta << "): [" << enc.lo() << ", "
                    << enc.hi() << "] misses [" << mpfr_get_d(lo, MPFR_RNDD) << ", "
                    << mpfr_get_d(hi, MPFR_RNDU) << "]";
    }
  }
  mpfr_clears(a, t, lo, hi, nullptr);
  finish("fal");
}

// Wide intervals: sin and cos must contain the value at every point, and ±1 when an extremum
// j·π/2 lies inside (decided here with a 400-bit π).
TEST_F(IntervalSoundnessTest, SinCosOfWideIntervalsContainPointsAndExtrema) {
  constexpr int kIntervals = kPointsPerFunction / 10;
  mpfr_t q;
  mpfr_init2(q, kPiBits);
  mpfr_srcptr p = half_pi_;
  int missed_extrema = 0;
  for (int i = 0; i < kIntervals; ++i) {
    const double a = sin_cos_argument() * (coin() ? 1.0 : 1e-6);
    const double b = a + (coin() ? log_uniform(-15.0, 1.0, false) : 0.0) * std::fabs(a) +
                     log_uniform(-16.0, 0.7, false);
    if (!(a < b) || !std::isfinite(b)) continue;
    const Interval box(a, b);
    const Interval s = sin(box), c = cos(box);
    for (int k = 0; k < 4; ++k) {
      const double x = k == 0 ? a : (k == 1 ? b : uniform(a, b));
      mpfr_set_d(x_, x, MPFR_RNDN);
      const auto what = [&] {
        return "[" + std::to_string(a) + ", " + std::to_string(b) + "] at " + std::to_string(x);
      };
      check(what, s, mpfr_sin(r_, x_, MPFR_RNDN));
      check(what, c, mpfr_cos(r_, x_, MPFR_RNDN));
    }
    // Integers j with j·π/2 in [a, b]: from ceil(a/(π/2)) to floor(b/(π/2)), in 400 bits.
    mpfr_set_d(q, a, MPFR_RNDN);
    mpfr_div(q, q, p, MPFR_RNDN);
    mpfr_ceil(q, q);
    const double j0 = mpfr_get_d(q, MPFR_RNDN);
    mpfr_set_d(q, b, MPFR_RNDN);
    mpfr_div(q, q, p, MPFR_RNDN);
    mpfr_floor(q, q);
    const double j1 = mpfr_get_d(q, MPFR_RNDN);
    // Beyond 2^50 the double j's are not consecutive integers; interval.h gives [-1, 1] there.
    if (std::fabs(j0) > 0x1p50 || std::fabs(j1) > 0x1p50) {
      EXPECT_TRUE(s == Interval(-1.0, 1.0) && c == Interval(-1.0, 1.0)) << a << " " << b;
      continue;
    }
    for (int m = 0; j0 + m <= j1 && m <= 4; ++m) {
      const double j = j0 + m;
      const int r = static_cast<int>(j - 4.0 * std::floor(j / 4.0));
      const bool ok = (r == 1 ? s.hi() == 1.0 : true) && (r == 3 ? s.lo() == -1.0 : true) &&
                      (r == 0 ? c.hi() == 1.0 : true) && (r == 2 ? c.lo() == -1.0 : true);
      if (!ok && ++missed_extrema <= kMaxReported) {
        ADD_FAILURE() << "[" << a << ", " << b << "] contains " << j << "·π/2 but sin gives ["
                      << s.lo() << ", " << s.hi() << "], cos [" << c.lo() << ", " << c.hi() << "]";
      }
    }
  }
  mpfr_clear(q);
  EXPECT_EQ(missed_extrema, 0);
  std::printf("[ soundness ] wide sin/cos: %d point checks, %d misses\n", checked_, failures_);
  EXPECT_EQ(failures_, 0);
}

// The constants the range reductions rely on: [double(π), next] and [double(π)/2, next]
// enclose π and π/2.
TEST_F(IntervalSoundnessTest, PiEnclosureContainsPi) {
  mpfr_t p;
  mpfr_init2(p, kPiBits);
  mpfr_const_pi(p, MPFR_RNDN);
  EXPECT_LT(mpfr_cmp_d(p, pi_interval().hi()), 0);
  EXPECT_GT(mpfr_cmp_d(p, pi_interval().lo()), 0);
  mpfr_div_ui(p, p, 2, MPFR_RNDN);
  EXPECT_GT(mpfr_cmp_d(p, kPi / 2.0), 0);
  mpfr_clear(p);
}

// The arithmetic's exactness claims on random operands: the enclosures of +, -, ×, ÷, sqrt
// are the correctly rounded bounds (one ulp apart exactly when the result is inexact).
TEST_F(IntervalSoundnessTest, ArithmeticEnclosesMpfrAndIsTightest) {
  for (int i = 0; i < kPointsPerFunction / 4; ++i) {
    const double a = log_uniform(-300.0, 300.0, true) * (small_int(0, 9) == 0 ? 0.0 : 1.0);
    const double b = coin() ? log_uniform(-300.0, 300.0, true) : a * uniform(-2.0, 2.0);
    const double nb = b == 0.0 ? 1.0 : b;
    mpfr_set_d(x_, a, MPFR_RNDN);
    mpfr_set_d(y_, b, MPFR_RNDN);
    check([] { return std::string("+"); }, Interval(a) + Interval(b),
          mpfr_add(r_, x_, y_, MPFR_RNDN));
    check([] { return std::string("-"); }, Interval(a) - Interval(b),
          mpfr_sub(r_, x_, y_, MPFR_RNDN));
    check([] { return std::string("*"); }, Interval(a) * Interval(b),
          mpfr_mul(r_, x_, y_, MPFR_RNDN));
    mpfr_set_d(y_, nb, MPFR_RNDN);
    check([] { return std::string("/"); }, Interval(a) / Interval(nb),
          mpfr_div(r_, x_, y_, MPFR_RNDN));
    mpfr_set_d(x_, std::fabs(a), MPFR_RNDN);
    check([] { return std::string("sqrt"); }, sqrt(Interval(std::fabs(a))),
          mpfr_sqrt(r_, x_, MPFR_RNDN));
  }
  std::printf("[ soundness ] arithmetic: %d checks, %d misses\n", checked_, failures_);
  EXPECT_EQ(failures_, 0);
}

}  // namespace
}  // namespace qc
