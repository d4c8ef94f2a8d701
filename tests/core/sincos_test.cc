// SPDX-License-Identifier: MIT
// qc::sin_cos against MPFR's correctly rounded sin and cos: below one unit in the last place on
// its fast range, exact symmetries and special values, and the constants of its reduction.
#include "quadcert/core/sincos.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "quadcert/core/scalar.h"

namespace qc {
namespace {

/// Error of `approx` against the function's value at `x`, in units of the last place of the
/// exact value, computed with 256-bit MPFR (`f` is mpfr_sin or mpfr_cos).
class UlpError {
 public:
  UlpError() { mpfr_inits2(256, x_, exact_, diff_, static_cast<mpfr_ptr>(nullptr)); }
  ~UlpError() { mpfr_clears(x_, exact_, diff_, static_cast<mpfr_ptr>(nullptr)); }
  UlpError(const UlpError&) = delete;
  UlpError& operator=(const UlpError&) = delete;

  double operator()(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), double x, double approx) {
    mpfr_set_d(x_, x, MPFR_RNDN);
    f(exact_, x_, MPFR_RNDN);
    const double exact_d = mpfr_get_d(exact_, MPFR_RNDN);
    // ulp of the exact value: the spacing of doubles at its magnitude (denormals aside, which
    // sin and cos of this range do not reach except sin of tiny x, checked separately).
    int exponent = 0;
    std::frexp(exact_d, &exponent);
    const double ulp = std::ldexp(1.0, exponent - 53);
    mpfr_sub_d(diff_, exact_, approx, MPFR_RNDN);
    return std::abs(mpfr_get_d(diff_, MPFR_RNDN)) / ulp;
  }

 private:
  mpfr_t x_, exact_, diff_;
};

double max_error_over(const std::vector<double>& xs) {
  UlpError err;
  double worst = 0.0;
  for (double x : xs) {
    const SinCosValue v = sin_cos(x);
    worst = std::max(worst, err(mpfr_sin, x, v.sin));
    worst = std::max(worst, err(mpfr_cos, x, v.cos));
  }
  return worst;
}

// Below one ulp: the reduction's error is below 2^-60 relative (file comment of sincos.h), the
// series' truncation below 2^-58 of the result, and the last addition rounds once (half an
// ulp), so the sum of the rest must stay below half an ulp.
TEST(SinCosTest, ErrorBelowOneUlpOnRandomArgumentsOfTheFastRange) {
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> wide(-kSinCosFastRangeRad, kSinCosFastRangeRad);
  std::uniform_real_distribution<double> attitude(-0.8, 0.8);
  std::vector<double> xs;
  for (int i = 0; i < 100000; ++i) xs.push_back(wide(rng));
  for (int i = 0; i < 100000; ++i) xs.push_back(attitude(rng));
  EXPECT_LT(max_error_over(xs), 1.0);
}

TEST(SinCosTest, ErrorBelowOneUlpNextToEveryMultipleOfHalfPiInRange) {
  // The doubles nearest k·π/2 are where the reduced argument is smallest and its relative
  // error largest; 16 neighbours on each side of each.
  std::vector<double> xs;
  const int kmax = int(kSinCosFastRangeRad / (kPi / 2.0));
  for (int k = -kmax; k <= kmax; ++k) {
    double x = double(k) * (kPi / 2.0);
    for (int i = 0; i < 16; ++i) x = std::nextafter(x, -1e300);
    for (int i = 0; i < 33; ++i, x = std::nextafter(x, 1e300)) xs.push_back(x);
  }
  // And either side of π/4, where the fast path without reduction ends.
  double x = kPi / 4.0;
  for (int i = 0; i < 16; ++i) x = std::nextafter(x, 0.0);
  for (int i = 0; i < 33; ++i, x = std::nextafter(x, 1.0)) {
    xs.push_back(x);
    xs.push_back(-x);
  }
  EXPECT_LT(max_error_over(xs), 1.0);
}

TEST(SinCosTest, OddAndEvenExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kSinCosFastRangeRad, kSinCosFastRangeRad);
  for (int i = 0; i < 10000; ++i) {
    const double x = u(rng);
    const SinCosValue p = sin_cos(x), m = sin_cos(-x);
    EXPECT_EQ(m.sin, -p.sin) << x;
    EXPECT_EQ(m.cos, p.cos) << x;
  }
}

TEST(SinCosTest, ZerosTinyArgumentsAndSpecialValues) {
  EXPECT_EQ(sin_cos(0.0).sin, 0.0);
  EXPECT_FALSE(std::signbit(sin_cos(0.0).sin));
  EXPECT_TRUE(std::signbit(sin_cos(-0.0).sin));  // sin(-0) = -0
  EXPECT_EQ(sin_cos(0.0).cos, 1.0);
  // |x| < 2^-27: sin x rounds to x and cos x to 1 (x³/6 and x²/2 are below half an ulp).
  for (double x : {1e-300, 1e-20, 1e-9, -3e-9, 5e-324}) {
    EXPECT_EQ(sin_cos(x).sin, x) << x;
    EXPECT_EQ(sin_cos(x).cos, 1.0) << x;
  }
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::quiet_NaN()).sin));
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::infinity()).cos));
}

TEST(SinCosTest, BeyondTheFastRangeIsTheStandardLibrarys) {
  for (double x : {100.5, -1e3, 12345.678, 1e22}) {
    EXPECT_EQ(sin_cos(x).sin, std::sin(x)) << x;
    EXPECT_EQ(sin_cos(x).cos, std::cos(x)) << x;
  }
}

std::uint64_t bits_of(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The reduction's premise: P1 and P2 have at most 33 significant bits (so k·P1 and k·P2 are
// exact for |k| < 2^20) and P1 + P2 + P3 is π/2 to within 2^-120 (P3 rounds the rest, whose
// first bit is at 2^-69: half an ulp of P3 is 2^-122).
TEST(SinCosTest, ReductionConstantsSplitHalfPi) {
  using namespace sincos_detail;
  const std::uint64_t low20 = (std::uint64_t(1) << 20) - 1;
  EXPECT_EQ(bits_of(kPio2Hi) & low20, 0u);
  EXPECT_EQ(bits_of(kPio2Mid) & low20, 0u);
  mpfr_t pi, sum;
  mpfr_inits2(512, pi, sum, static_cast<mpfr_ptr>(nullptr));
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_div_2ui(pi, pi, 1, MPFR_RNDN);
  mpfr_set_d(sum, kPio2Hi, MPFR_RNDN);
  mpfr_add_d(sum, sum, kPio2Mid, MPFR_RNDN);
  mpfr_add_d(sum, sum, kPio2Lo, MPFR_RNDN);
  mpfr_sub(sum, sum, pi, MPFR_RNDN);
  EXPECT_LT(std::abs(mpfr_get_d(sum, MPFR_RNDN)), std::ldexp(1.0, -120));
  // 2/π and π/4 are the doubles nearest (2/π) and below (π/4).
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_ui_div(sum, 2, pi, MPFR_RNDN);
  EXPECT_EQ(kTwoOverPi, mpfr_get_d(sum, MPFR_RNDN));
  mpfr_div_2ui(pi, pi, 2, MPFR_RNDN);
  EXPECT_EQ(kPio4, mpfr_get_d(pi, MPFR_RNDD));
  mpfr_clears(pi, sum, static_cast<mpfr_ptr>(nullptr));
}

TEST(SinCosTest, GenericFormUsesTheSameValuesOnDouble) {
  for (double x : {0.3, -1.2, 4.0, 99.0}) {
    const SinCosOf<double> g = sin_cos_of(x);
    EXPECT_EQ(g.sin, sin_cos(x).sin);
    EXPECT_EQ(g.cos, sin_cos(x).cos);
  }
}

}  // namespace
}  // namespace qc
