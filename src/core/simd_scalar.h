// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The SIMD scalar of the core layer: fast double-precision arctangent and log1p for the
/// Lyapunov checker's hot loop, two lanes at a time on baseline x86-64 (SSE2, GCC vector
/// extensions, no -march flag), and thin scalar types (qc::FastAtanReal, qc::Fast<N>) that make
/// the templated equations (qc::position_virtual_control of (9), V1 of
/// loops/position_lyapunov.h) use them, so that every equation is still written once.
///
/// atan: Cephes' algorithm (S. Moshier): reduce |x| to [0, 0.66] with
/// atan x = π/2 - atan(1/x) for |x| > tan(3π/8) and atan x = π/4 + atan((x-1)/(x+1)) for
/// |x| > 0.66, then a (4, 5) rational approximation in x². Cephes states a peak relative error
/// of 1.9e-16 over the whole line; tests/core/simd_scalar_test.cc measures it against
/// std::atan (max error <= 2 ulp asserted). The reduction is done by selects, so both lanes
/// run the same instructions.
///
/// log1p (u >= 0 only: V1 needs ln(1 + Δ²)): fdlibm's (Sun, 1993) method: x = 1 + u rounded,
/// c = (u - (x - 1))/x the rounding correction, x = 2^k·f with f in [√½, √2), and
/// ln f = 2 atanh(s), s = (f-1)/(f+1), by fdlibm's degree-14 polynomial Lg1..Lg7 (error
/// < 2^-58.45 on the reduced range); fdlibm documents < 1 ulp. The test asserts <= 2 ulp
/// against std::log1p from 1e-300 to 1e300.
///
/// Cost on this machine (AMD EPYC, GCC 12 -O3, SSE2 only), throughput per lane: glibc's
/// atan about 8 ns, atan_fast_lanes about 3.6 ns, log1p_fast_lanes about 3.7 ns; one RK4 step
/// of the error-system check (8 atan, 2 log1p) about 50 ns per lane
/// (benchmarks/lyapunov_bench.cc, BM_ErrorSystemLockstepLanes).

#include <cmath>
#include <cstdint>
#include <limits>

#include "quadcert/core/scalar.h"

namespace qc {

/// `N` doubles as one GCC vector (N = 2: one SSE2 register; N = 4: one AVX register). D: the
/// doubles, I: lane masks (a comparison gives all-ones or zero lanes), U: the unsigned bit
/// patterns. Wider packs are arrays of these (qc::Fast). N = 4 is only for code compiled for
/// AVX2 (a function with __attribute__((target("avx2"))) that inlines everything it calls,
/// chosen at run time: lyapunov/subsystems.cc): without AVX, GCC lowers comparisons and
/// selects of 32-byte vectors lane by lane. AVX2 without FMA rounds every operation as SSE2
/// does, so both give the same bits.
template <int N>
struct SimdTypes;
template <>
struct SimdTypes<2> {
  typedef double D __attribute__((vector_size(16)));
  typedef std::int64_t I __attribute__((vector_size(16)));
  typedef std::uint64_t U __attribute__((vector_size(16)));
};
template <>
struct SimdTypes<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef std::int64_t I __attribute__((vector_size(32)));
  typedef std::uint64_t U __attribute__((vector_size(32)));
};
template <int N>
using SimdD = typename SimdTypes<N>::D;
template <int N>
using SimdI = typename SimdTypes<N>::I;
template <int N>
using SimdU = typename SimdTypes<N>::U;

template <int N>
SimdD<N> splat(double x) {
  return SimdD<N>{} + x;
}
template <int N>
SimdU<N> splat_bits(std::uint64_t x) {
  return SimdU<N>{} + x;
}
template <int N>
SimdU<N> bits_of(SimdD<N> x) {
  return reinterpret_cast<SimdU<N>>(x);
}
template <int N>
SimdD<N> from_bits(SimdU<N> b) {
  return reinterpret_cast<SimdD<N>>(b);
}
/// m ? a : b lane by lane (m from a comparison).
template <int N>
SimdD<N> select(SimdI<N> m, SimdD<N> a, SimdD<N> b) {
  return m ? a : b;
}
inline constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
/// |x| lane by lane.
template <int N>
SimdD<N> abs_lanes(SimdD<N> x) {
  return from_bits<N>(bits_of<N>(x) & ~splat_bits<N>(kSignBit));
}
/// std::fmax lane by lane, NaN included (a NaN argument yields the other one).
template <int N>
SimdD<N> fmax_lanes(SimdD<N> a, SimdD<N> b) {
  return select<N>(b != b, a, select<N>(a > b, a, b));  // a NaN: a > b false -> b
}

/// atan lane by lane (Cephes, see the file comment).
template <int N>
SimdD<N> atan_fast_lanes(SimdD<N> x) {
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
  using D = SimdD<N>;
  const SimdU<N> sign = bits_of<N>(x) & splat_bits<N>(kSignBit);
  const D a = abs_lanes<N>(x);
  const SimdI<N> big = a > splat<N>(kT3P8);
  const SimdI<N> mid = ~big & (a > splat<N>(kTP8));
  const D one = splat<N>(1.0), zero = splat<N>(0.0);
  const D num = select<N>(big, -one, select<N>(mid, a - 1.0, a));
  const D den = select<N>(big, a, select<N>(mid, a + 1.0, one));
  const D y = select<N>(big, splat<N>(kPio2), select<N>(mid, splat<N>(kPio4), zero));
  const D extra =
      select<N>(big, splat<N>(kMoreBits), select<N>(mid, splat<N>(0.5 * kMoreBits), zero));
  const D r0 = num / den;
  const D z = r0 * r0;
  const D p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
  const D q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
  const D r = z * p / q * r0 + r0;
  // y + (r + extra) >= +0 for a >= 0, so or-ing in x's sign bit is copysign.
  return from_bits<N>(bits_of<N>(y + (r + extra)) | sign);
}

/// ln(1 + u) lane by lane for u >= 0 (fdlibm, see the file comment); +inf for u = +inf, NaN
/// for NaN or u < 0 (never a wrong number).
template <int N>
SimdD<N> log1p_fast_lanes(SimdD<N> u) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 3fe62e42 fee00000
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // 3dea39ef 35793c76
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  /// The bits of √½ rounded down: x - kOff has the exponent k of x = 2^k·f, f in [√½, √2).
  constexpr std::uint64_t kOff = 0x3fe6a09e667f3bcdULL;
  /// 2^52 as a double: or-ing a small integer into its mantissa and subtracting converts it.
  constexpr std::uint64_t kTwo52Bits = 0x4330000000000000ULL;
  constexpr int kMantissaBits = 52;
  using D = SimdD<N>;
  const D x = 1.0 + u;  // >= 1: x - kOff has no borrow, k >= 0
  const D c = (u - (x - 1.0)) / x;
  const SimdU<N> ix = bits_of<N>(x);
  const SimdU<N> kbits = (ix - kOff) >> kMantissaBits;
  const D k = from_bits<N>(kbits | kTwo52Bits) - splat<N>(0x1p52);
  const D fm1 = from_bits<N>(ix - (kbits << kMantissaBits)) - 1.0;  // exact (Sterbenz)
  const D hfsq = 0.5 * fm1 * fm1;
  const D s = fm1 / (2.0 + fm1);
  const D z = s * s;
  const D w = z * z;
  const D t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const D t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const D r = t2 + t1;
  const D res = k * kLn2Hi - ((hfsq - (s * (hfsq + r) + (k * kLn2Lo + c))) - fm1);
  const D inf = splat<N>(std::numeric_limits<double>::infinity());
  const D nan = splat<N>(std::numeric_limits<double>::quiet_NaN());
  return select<N>(u >= splat<N>(0.0), select<N>(u < inf, res, inf), nan);
}

/// Scalar forms (the same instructions on one lane, so they agree bit for bit with a lane).
inline double atan_fast(double x) { return atan_fast_lanes<2>(splat<2>(x))[0]; }
inline double log1p_fast(double u) { return log1p_fast_lanes<2>(splat<2>(u))[0]; }

/// A double whose atan is atan_fast: lets the templated equations run the fast arctangent.
struct FastAtanReal {
  double v;
  FastAtanReal(double x = 0.0) : v(x) {}  // NOLINT: implicit, like a scalar
};
template <>
struct ScalarTraits<FastAtanReal> {
  static double value(const FastAtanReal& x) { return x.v; }
};
inline FastAtanReal atan(const FastAtanReal& x) { return atan_fast(x.v); }
inline FastAtanReal abs(const FastAtanReal& x) { return std::fabs(x.v); }
inline FastAtanReal operator+(FastAtanReal a, FastAtanReal b) { return a.v + b.v; }
inline FastAtanReal operator-(FastAtanReal a, FastAtanReal b) { return a.v - b.v; }
inline FastAtanReal operator*(FastAtanReal a, FastAtanReal b) { return a.v * b.v; }
inline FastAtanReal operator-(FastAtanReal a) { return -a.v; }

/// `N` lanes of doubles (N a multiple of the pack width PW: N/PW registers of PW = 2 (SSE2) or
/// 4 (AVX, see SimdTypes) lanes) whose atan and log1p are atan_fast_lanes and
/// log1p_fast_lanes: the templated equations run on it unchanged (a double operand is
/// broadcast to every lane). Every operation covers all N/PW registers, so the registers'
/// dependency chains interleave (the arctangent chain of one register is latency bound).
template <int N, int PW = 2>
struct Fast {
  static_assert(PW == 2 || PW == 4, "Fast<N, PW>: packs of 2 (SSE2) or 4 (AVX) lanes");
  static_assert(N >= PW && N % PW == 0, "Fast<N, PW>: N a multiple of PW");
  static constexpr int kParts = N / PW;
  static constexpr int kPackWidth = PW;
  using Part = SimdD<PW>;
  Part part[kParts];
  Fast(double x = 0.0) {  // NOLINT: implicit, like a scalar
    for (Part& p : part) p = splat<PW>(x);
  }
  double lane(int j) const { return part[j / PW][j % PW]; }
  void set_lane(int j, double x) { part[j / PW][j % PW] = x; }
  template <class F>
  static Fast map(const Fast& a, F f) {
    Fast r;
    for (int i = 0; i < kParts; ++i) r.part[i] = f(a.part[i]);
    return r;
  }
  template <class F>
  static Fast map(const Fast& a, const Fast& b, F f) {
    Fast r;
    for (int i = 0; i < kParts; ++i) r.part[i] = f(a.part[i], b.part[i]);
    return r;
  }
  friend Fast atan(const Fast& x) {
    return map(x, [](Part p) { return atan_fast_lanes<PW>(p); });
  }
  friend Fast abs(const Fast& x) {
    return map(x, [](Part p) { return abs_lanes<PW>(p); });
  }
  friend Fast log1p(const Fast& x) {
    return map(x, [](Part p) { return log1p_fast_lanes<PW>(p); });
  }
  friend Fast operator+(const Fast& a, const Fast& b) {
    return map(a, b, [](Part p, Part q) { return p + q; });
  }
  friend Fast operator-(const Fast& a, const Fast& b) {
    return map(a, b, [](Part p, Part q) { return p - q; });
  }
  friend Fast operator*(const Fast& a, const Fast& b) {
    return map(a, b, [](Part p, Part q) { return p * q; });
  }
  friend Fast operator/(const Fast& a, const Fast& b) {
    return map(a, b, [](Part p, Part q) { return p / q; });
  }
  friend Fast operator-(const Fast& a) {
    return map(a, [](Part p) { return -p; });
  }
};

}  // namespace qc
