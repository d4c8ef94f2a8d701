// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// sin and cos of a double together, without a call into libm on the simulator's hot path.
///
/// qc::sin_cos(x) returns sin x and cos x with an error below one unit in the last place on
/// |x| <= kSinCosFastRangeRad (tests/core/sincos_test.cc measures it against MPFR's correctly
/// rounded values) and hands larger or non-finite arguments to std::sin and std::cos. It uses
/// only +, -, × and ÷ of IEEE doubles in a fixed order, so it gives the same bits on every
/// x86-64 (and any IEEE) machine, as long as the compiler does not contract a·b + c into a
/// fused multiply-add (the project builds without -ffp-contract=fast on a target with FMA; see
/// CMakeLists.txt).
///
/// Why it exists: the plant (1)-(6) evaluates the sines and cosines of three Euler angles at
/// each of RK4's four stages, twelve sincos per sample. glibc's sincos is correctly rounded in
/// almost every case but costs about 130 instructions (argument classification, saving and
/// restoring the floating-point environment, table look-up); this one takes about 60 and
/// two predictable branches. Its results differ from glibc's in the last bit for some arguments
/// (README, "Where the time goes").
///
/// The method (textbook; Muller, "Elementary Functions", 3rd ed., §11 and §5): Cody–Waite
/// reduction r = x - k·π/2, k = nearest(x·2/π), with π/2 split in three parts whose first two
/// have 33 significant bits, so that k·P1 and k·P2 are exact for |k| < 2^20, and the reduced
/// argument kept as a sum of two doubles (the rounding of the reduction enters the result as
/// r_lo·cos r and -r_lo·sin r); then the Taylor
/// series of sin and cos on |r| <= π/4 (truncated where the next term is below 2^-60 of the
/// result) evaluated by Horner's rule in r², and the quadrant k mod 4 picks ±sin r or ±cos r.
/// The cosine is summed as w + ((1 - w) - r²/2 + r⁴·q) with w = 1 - r²/2 so that the rounding of
/// w is recovered.

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace qc {

/// The largest |x| [rad] that qc::sin_cos reduces itself; beyond it, std::sin and std::cos.
/// The three-part reduction keeps the reduced argument's relative error below 2^-60 for
/// |k| <= 64: the closest a double of this range comes to a multiple of π/2 is far above
/// k·2^-118 (tests/core/sincos_test.cc checks the doubles next to every kπ/2 in range).
inline constexpr double kSinCosFastRangeRad = 100.0;

struct SinCosValue {
  double sin = 0.0;
  double cos = 0.0;
};

namespace sincos_detail {
// π/2 = P1 + P2 + P3: P1 and P2 have 33 significant bits, P3 is the rounding of the rest.
// (The bits follow from π's binary expansion; tests/core/sincos_test.cc checks them in MPFR.)
inline constexpr double kPio2Hi = 0x1.921fb54400000p+0;
inline constexpr double kPio2Mid = 0x1.0b4611a600000p-34;
inline constexpr double kPio2Lo = 0x1.3198a2e037073p-69;
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;  // 2/π rounded
inline constexpr double kPio4 = 0x1.921fb54442d18p-1;       // π/4 rounded down
inline constexpr double kTinyRad = 0x1p-27;
// 1.5·2^52: adding and subtracting it rounds |t| < 2^51 to the nearest integer (ties to even).
inline constexpr double kRoundToInteger = 6755399441055744.0;

/// 1/n! for the Taylor coefficients, computed in double from exact integers.
constexpr double inverse_factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= double(i);  // exact: 18! < 2^53
  return 1.0 / f;
}
}  // namespace sincos_detail

/// sin x and cos x (see the file comment).
inline SinCosValue sin_cos(double x) {
  using namespace sincos_detail;
  if (!(std::abs(x) <= kSinCosFastRangeRad)) return {std::sin(x), std::cos(x)};  // NaN too
  // |x| < 2^-27: sin x rounds to x (x³/6 is below half an ulp of x) and cos x to 1; this also
  // keeps the sign of a zero.
  if (std::abs(x) < kTinyRad) return {x, 1.0};
  // |x| <= π/4 (the loop's attitude angles, almost always) needs no reduction: k = 0, r = x.
  // Otherwise r = r_hi + r_lo = x - k·π/2 as a double-double: x - k·P1 is exact (Sterbenz),
  // k·P2 is exact, and the rounding of the subtraction goes into r_lo with k·P3 (so that the
  // reduction adds no half-ulp of r to the result).
  double r = x, r_lo = 0.0;
  std::int64_t quadrant = 0;
  if (!(std::abs(x) <= kPio4)) {
    const double kf = (x * kTwoOverPi + kRoundToInteger) - kRoundToInteger;
    const double a = x - kf * kPio2Hi;
    const double b = kf * kPio2Mid;
    const double t = a - b;
    const double tail = ((a - t) - b) - kf * kPio2Lo;
    r = t + tail;
    r_lo = tail - (r - t);
    quadrant = static_cast<std::int64_t>(kf) & 3;
  }
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r = r + r·z·P(z), P(z) = Σ_{j=0}^{7} (-1)^(j+1) z^j / (2j+3)!  (up to r^17), by Estrin's
  // scheme (short dependency chains: the loop's RK4 stages wait on these); sin(r + r_lo) adds
  // r_lo·cos r ≈ r_lo·(1 - z/2).
  constexpr double s3 = -inverse_factorial(3), s5 = inverse_factorial(5);
  constexpr double s7 = -inverse_factorial(7), s9 = inverse_factorial(9);
  constexpr double s11 = -inverse_factorial(11), s13 = inverse_factorial(13);
  constexpr double s15 = -inverse_factorial(15), s17 = inverse_factorial(17);
  const double ps =
      ((s3 + z * s5) + z2 * (s7 + z * s9)) + z4 * ((s11 + z * s13) + z2 * (s15 + z * s17));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double sin_r = r + (r * z * ps + r_lo * w);
  // cos r = 1 - z/2 + z²·Q(z), Q(z) = Σ_{j=0}^{6} (-1)^j z^j / (2j+4)!  (up to r^16), summed as
  // w + ((1 - w) - z/2 + ...) to recover the rounding of w; cos(r + r_lo) adds -r_lo·sin r.
  constexpr double c4 = inverse_factorial(4), c6 = -inverse_factorial(6);
  constexpr double c8 = inverse_factorial(8), c10 = -inverse_factorial(10);
  constexpr double c12 = inverse_factorial(12), c14 = -inverse_factorial(14);
  constexpr double c16 = inverse_factorial(16);
  const double pc = ((c4 + z * c6) + z2 * (c8 + z * c10)) + z4 * ((c12 + z * c14) + z2 * c16);
  const double cos_r = w + (((1.0 - w) - hz) + (z2 * pc - r * r_lo));
  switch (quadrant) {
    case 0:
      return {sin_r, cos_r};
    case 1:
      return {cos_r, -sin_r};
    case 2:
      return {-sin_r, -cos_r};
    default:
      return {-cos_r, sin_r};
  }
}

/// sin and cos of `x` on any scalar of the project: qc::sin_cos on `double`, the scalar's own
/// sin and cos otherwise (qc::AutoDiff's take their values from qc::sin_cos, so a loop on AD
/// has the values of the loop on `double`; an interval's are enclosures).
template <class S>
struct SinCosOf {
  S sin{};
  S cos{};
};

template <class S>
SinCosOf<S> sin_cos_of(const S& x) {
  if constexpr (std::is_same_v<S, double>) {
    const SinCosValue v = sin_cos(x);
    return {v.sin, v.cos};
  } else {
    using std::cos;
    using std::sin;
    return {S(sin(x)), S(cos(x))};
  }
}

}  // namespace qc
