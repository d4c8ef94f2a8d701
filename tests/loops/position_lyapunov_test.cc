// SPDX-License-Identifier: MIT
#include "quadcert/loops/position_lyapunov.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"

namespace qc {
namespace {

const PositionAxisGains kTable1X{5.0, 0.5, 2.3, 7.5};

TEST(PositionLyapunovTest, AtanAntiderivativeHasDerivativeAtan) {
  // Φ'(Δ) = atan Δ (proofs/theorem1.md); central difference with h = 1e-5 has error
  // h²/6·|Φ'''| <= 1e-11 (|Φ'''| = |2Δ/(1+Δ²)²| <= 0.65).
  for (double d : {-30.0, -2.0, -0.3, 0.0, 0.1, 1.0, 7.0}) {
    const double h = 1e-5;
    const double num = (atan_antiderivative(d + h) - atan_antiderivative(d - h)) / (2 * h);
    EXPECT_NEAR(num, std::atan(d), 1e-8) << d;
  }
}

TEST(PositionLyapunovTest, V1IsZeroAtOriginAndPositiveElsewhere) {
  EXPECT_EQ(position_v1(kTable1X, 0.0, 0.0), 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng), b = u(rng);
    EXPECT_GT(position_v1(kTable1X, a, b), 0.0);
  }
  // Small states: V1 ≈ ½ [m (k x1 + l x2)² + n (l x2)² + k x2²] > 0 (Φ(Δ) ≈ Δ²/2), and log1p
  // keeps it accurate: at (1e-8, 0) V1 = ½·m·(k·1e-8)² = 1.3225e-15.
  EXPECT_NEAR(position_v1(kTable1X, 1e-8, 0.0), 0.5 * 5.0 * std::pow(2.3e-8, 2), 1e-22);
}

TEST(PositionLyapunovTest, ClosedFormEqualsGradientAlongErrorSystem) {
  // Along (7)-(9) the closed form is an algebraic identity (proofs/theorem1_check.cc), so it
  // must agree with ∇V1·(x̃2, τ - ẍ^d) to rounding.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng), b = u(rng);
    const double along =
        position_v1_dot_along(kTable1X, a, b, position_error_accel(kTable1X, a, b));
    const double closed = position_v1_dot_closed_form(kTable1X, a, b);
    EXPECT_NEAR(along, closed, 1e-12 * (1.0 + std::abs(closed)));
    EXPECT_LT(closed, 0.0);
  }
}

TEST(PositionLyapunovTest, GradientMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (auto [a, b] : {std::pair{0.3, -0.7}, std::pair{-2.0, 1.5}, std::pair{4.0, 0.01}}) {
    const auto g = position_v1_gradient(kTable1X, a, b);
    EXPECT_NEAR(g[0], (position_v1(kTable1X, a + h, b) - position_v1(kTable1X, a - h, b)) / (2 * h),
                1e-6);
    EXPECT_NEAR(g[1], (position_v1(kTable1X, a, b + h) - position_v1(kTable1X, a, b - h)) / (2 * h),
                1e-6);
  }
}

// The hand-derived ∇V1 (kept because the SIMD checker and the interval certificate need its
// closed form, which AD on those scalars would not give) is the gradient AD takes of V1 itself,
// to rounding, across the saturated and linear regions.
TEST(PositionLyapunovTest, GradientIsTheAutoDiffGradientOfV1) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 200; ++i) {
    const double a = u(rng), b = u(rng);
    const AutoDiff v = position_v1(kTable1X, make_variable(a, 2, 0), make_variable(b, 2, 1));
    const auto g = position_v1_gradient(kTable1X, a, b);
    EXPECT_NEAR(g[0], v.derivatives()(0), 1e-13 * (1.0 + std::abs(g[0]))) << a << " " << b;
    EXPECT_NEAR(g[1], v.derivatives()(1), 1e-13 * (1.0 + std::abs(g[1]))) << a << " " << b;
  }
}

TEST(PositionLyapunovTest, ConstantPerturbationMakesV1DotPositiveNearOrigin) {
  // With x̃2' = τ - ẍ^d + d, at the origin V1' = ∇V1(0)·(0, d) = 0, and at x̃ = (0, ε) with
  // small ε of the sign of d: V1' ≈ (m l + n l + k)·ε·d - O(ε²) > 0.
  const double d = 0.5, eps = 1e-4;
  const double along =
      position_v1_dot_along(kTable1X, 0.0, eps, position_error_accel(kTable1X, 0.0, eps) + d);
  EXPECT_GT(along, 0.0);
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// Issue 8 §3: near the origin the interval forms must show what the proof shows, V1 >= 0 and
// V1' <= 0, on the box [-0.01, 0.01]² with Table 1's x gains (the textbook forms enclose V1 to
// [-0.076, 0.051] and V1' to [-2.07, 2.07] there).
TEST(PositionLyapunovIntervalTest, V1AndItsClosedFormDerivativeHaveTheirSignsNearTheOrigin) {
  const PositionAxisGains g;  // Table 1 (x axis): m = 5, n = 0.5, k = 2.3, l = 7.5
  const Interval box(-0.01, 0.01);
  const Interval v1 = position_v1(g, box, box);
  const Interval v1dot = position_v1_dot_closed_form(g, box, box);
  EXPECT_GE(v1.lo(), 0.0);
  EXPECT_LE(v1dot.hi(), 0.0);
  // And they are not trivially wide: V1 <= m·Φ(0.098) + n·Φ(0.075) + ½k·1e-4 < 0.03.
  EXPECT_LT(v1.hi(), 0.03);
  // Φ is even and increasing in |Δ|: on [-a, b] its enclosure is [0, Φ(max(a, b))].
  const Interval phi = atan_antiderivative(Interval(-0.5, 2.0));
  EXPECT_EQ(phi.lo(), 0.0);
  EXPECT_NEAR(phi.hi(), atan_antiderivative(2.0), 1e-14);  // a few ulps of widening
  EXPECT_GT(atan_antiderivative(Interval(1.0, 2.0)).lo(), 0.0);
}

TEST(PositionLyapunovIntervalTest, EvenFormsGiveTheTextbookDoubles) {
  const PositionAxisGains g;
  for (double e1 : {-1.3, -0.01, 0.0, 0.2, 3.0}) {
    for (double e2 : {-2.0, -1e-3, 0.0, 0.7, 4.0}) {
      const double s = g.k * e1 + g.l * e2, w = g.l * e2;
      const double q = g.m * std::atan(s) + g.n * std::atan(w);
      // Equal up to the rounding of -l·(q·q) versus (-l·q)·q: a few ulps of |V1'|.
      const double textbook = -g.l * q * q - g.k * g.n * e2 * std::atan(w);
      EXPECT_NEAR(position_v1_dot_closed_form(g, e1, e2), textbook,
                  4e-16 * std::fabs(textbook) + 1e-300);
    }
  }
}

TEST(PositionLyapunovTest, DisturbedV1DotInQIsTheGradientAlongTheDisturbedSystem) {
  // position_v1_dot_disturbed_given_q against ∇V1·(x̃2, τ - ẍ^d + d) (position_v1_dot_along),
  // which never forms q: the cancellation of the k·x̃2·q terms is exact algebra, so the two
  // agree to rounding.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 2000; ++i) {
    const double e1 = u(rng), e2 = u(rng), d = 0.2 * u(rng);
    const double atan_s = std::atan(sliding_argument(kTable1X, e1, e2));
    const double atan_w = std::atan(velocity_argument(kTable1X, e2));
    const double q = position_law_q_given_atans(kTable1X, atan_s, atan_w);
    const double form = position_v1_dot_disturbed_given_q(kTable1X, e2, q, atan_w, d);
    const double along =
        position_v1_dot_along(kTable1X, e1, e2, position_error_accel(kTable1X, e1, e2) + d);
    EXPECT_NEAR(form, along, 1e-9 * (1.0 + std::fabs(along))) << e1 << ", " << e2;
  }
}

TEST(PositionLyapunovTest, DisturbedV1DotOnABoxContainsItsValueAtRandomPointsOfTheBox) {
  // On intervals of gains, state and d (q enclosed from the interval arctangents, as a plain
  // enclosure), the form contains the double form at every sampled point of the box.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto box = [&](double lo, double hi) {
    const double a = lo + (hi - lo) * u(rng), b = lo + (hi - lo) * u(rng);
    return Interval(std::min(a, b), std::max(a, b));
  };
  const auto at = [&](const Interval& x) { return x.lo() + x.width() * u(rng); };
  for (int i = 0; i < 300; ++i) {
    const PositionAxisGainsOf<Interval> g{box(1.0, 8.0), box(0.1, 1.0), box(1.0, 4.0),
                                          box(4.0, 10.0)};
    const Interval e1 = box(-3.0, 3.0), e2 = box(-3.0, 3.0), d = box(-0.5, 0.5);
    const Interval atan_s = atan(sliding_argument(g, e1, e2));
    const Interval atan_w = atan(velocity_argument(g, e2));
    const Interval q = position_law_q_given_atans(g, atan_s, atan_w);
    const Interval form = position_v1_dot_disturbed_given_q(g, e2, q, atan_w, d);
    for (int k = 0; k < 20; ++k) {
      const PositionAxisGains p{at(g.m), at(g.n), at(g.k), at(g.l)};
      const double x1 = at(e1), x2 = at(e2), dd = at(d);
      const double as = std::atan(sliding_argument(p, x1, x2));
      const double aw = std::atan(velocity_argument(p, x2));
      const double v =
          position_v1_dot_disturbed_given_q(p, x2, position_law_q_given_atans(p, as, aw), aw, dd);
      ASSERT_TRUE(form.contains(v)) << "[" << form.lo() << ", " << form.hi() << "] " << v;
    }
  }
}

}  // namespace
}  // namespace qc
