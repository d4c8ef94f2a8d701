// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A fast double-precision arctangent for the checker's hot loop, and a thin scalar type that
/// makes the templated equations (qc::position_virtual_control of (9)) use it, so that (9) is
/// still written once.
///
/// The algorithm is Cephes' atan (S. Moshier): reduce |x| to [0, 0.66] with
/// atan x = π/2 - atan(1/x) for |x| > tan(3π/8) and atan x = π/4 + atan((x-1)/(x+1)) for
/// |x| > 0.66, then a (4, 5) rational approximation in x². Cephes states a peak relative error
/// of 1.9e-16 over the whole line; tests/lyapunov/fast_atan_test.cc measures it against
/// std::atan (max error <= 2 ulp asserted). glibc's atan takes about 13 ns on this machine,
/// this one about a third of that, and atan is 80% of the error-system check's cost.

#include <cmath>

namespace qc {

inline double atan_fast(double x) {
  constexpr double kT3P8 = 2.41421356237309504880;           // tan(3π/8)
  constexpr double kTP8 = 0.66;                              // Cephes' switch point
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // π/2 - double(π/2)
  constexpr double kPio2 = 1.57079632679489661923;
  constexpr double kPio4 = 7.85398163397448309616e-1;
  constexpr double P0 = -8.750608600031904122785e-1, P1 = -1.615753718733365076637e1,
                   P2 = -7.500855792314704667340e1, P3 = -1.228866684490136173410e2,
                   P4 = -6.485021904942025371773e1;
  constexpr double Q0 = 2.485846490142306297962e1, Q1 = 1.650270098316988542046e2,
                   Q2 = 4.328810604912902668951e2, Q3 = 4.853903996359136964868e2,
                   Q4 = 1.945506571482613964425e2;
  // Reduction by selects; gcc keeps it branchy, which measured faster than an arithmetic
  // 0/1-factor form (benchmarks/lyapunov_bench.cc, BM_ErrorSystemFourLanes).
  const double a = std::abs(x);
  const bool big = a > kT3P8;
  const bool mid = !big && a > kTP8;
  const double num = big ? -1.0 : (mid ? a - 1.0 : a);
  const double den = big ? a : (mid ? a + 1.0 : 1.0);
  const double y = big ? kPio2 : (mid ? kPio4 : 0.0);
  const double extra = big ? kMoreBits : (mid ? 0.5 * kMoreBits : 0.0);
  const double r0 = num / den;
  const double z = r0 * r0;
  const double p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
  const double q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
  const double r = z * p / q * r0 + r0;
  return std::copysign(y + (r + extra), x);
}

/// A double whose atan is atan_fast: lets the templated equations run the fast arctangent.
struct FastAtanReal {
  double v;
  FastAtanReal(double x = 0.0) : v(x) {}  // NOLINT: implicit, like a scalar
};
inline double value_of(const FastAtanReal& x) { return x.v; }
inline FastAtanReal atan(const FastAtanReal& x) { return atan_fast(x.v); }
inline FastAtanReal operator+(FastAtanReal a, FastAtanReal b) { return a.v + b.v; }
inline FastAtanReal operator-(FastAtanReal a, FastAtanReal b) { return a.v - b.v; }
inline FastAtanReal operator*(FastAtanReal a, FastAtanReal b) { return a.v * b.v; }
inline FastAtanReal operator-(FastAtanReal a) { return -a.v; }

}  // namespace qc
