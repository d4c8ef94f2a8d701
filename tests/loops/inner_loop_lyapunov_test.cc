// SPDX-License-Identifier: MIT
#include "quadcert/loops/inner_loop_lyapunov.h"

#include <gtest/gtest.h>

#include "quadcert/core/interval.h"

namespace qc {
namespace {

TEST(InnerLoopLyapunovTest, V3DotClosedFormIsZetaTimesZetaDot) {
  EsoGains eso;
  NlsefGains nl;
  for (double zeta : {-2.0, -0.005, 0.0, 0.003, 0.7}) {
    const double vd = 1.3, e1 = -0.02;
    EXPECT_DOUBLE_EQ(inner_loop_v3_dot_closed_form(eso, nl, zeta, vd, e1),
                     zeta * inner_loop_zeta_dot(eso, nl, zeta, vd, e1));
  }
}

TEST(InnerLoopLyapunovTest, Zeta0IsTheInverseOfFalAtM1OverAlpha1) {
  // σ1 = ½, δ2 = 0.01: above the knee fal(ζ) = ζ^½, so ζ0 = (M1/α1)²; M1 = 30, α1 = 15 → 4.
  NlsefGains nl;  // α1 = 15
  EXPECT_NEAR(condition23_zeta0(nl, 30.0), 4.0, 1e-12);
  // Below the knee (fal(δ2) = 0.1): fal(ζ) = ζ/δ2^½ = 10 ζ, M1/α1 = 0.05 → ζ0 = 0.005.
  EXPECT_NEAR(condition23_zeta0(nl, 0.75), 0.005, 1e-15);
  // (23) for ζ0 = 4 needs α1 > 30/2 = 15.
  EXPECT_NEAR(condition23_alpha1_min(nl, 30.0, 4.0), 15.0, 1e-12);
}

TEST(InnerLoopLyapunovTest, V3DotNegativeOutsideZeta0WhenDriveBoundedByM1) {
  // The inequality chain of the proof: |g| <= M1 and |ζ| > ζ0 give V3' < 0.
  NlsefGains nl;
  EsoGains eso;
  const double m1 = 30.0, zeta0 = condition23_zeta0(nl, m1);
  for (double zeta : {-(zeta0 * 1.01), zeta0 * 1.01, 10 * zeta0}) {
    for (double g : {-m1, 0.0, m1}) {
      // g = v' + β1 e1 with e1 = 0.
      EXPECT_LT(inner_loop_v3_dot_closed_form(eso, nl, zeta, g, 0.0), 0.0);
    }
  }
  // Inside ζ0 the sign is not controlled: ζ = ζ0/2, g = M1 gives V3' > 0.
  EXPECT_GT(inner_loop_v3_dot_closed_form(eso, nl, zeta0 / 2, m1, 0.0), 0.0);
}

TEST(InnerLoopLyapunovTest, PointwiseAlpha1MinMakesV3DotZero) {
  NlsefGains nl;
  EsoGains eso;
  const double zeta = -0.3, g = 2.0;
  nl.alpha1 = pointwise_alpha1_min(nl, zeta, g);
  EXPECT_NEAR(inner_loop_v3_dot_closed_form(eso, nl, zeta, g, 0.0), 0.0, 1e-12);
}

// (23) as a margin: α1·fal(ζ0) - M1 is zero at the α1 condition23_alpha1_min returns, and
// positive above it (ζ0 = 4 above the knee: fal = 2, α1* = 15 for M1 = 30).
TEST(InnerLoopLyapunovTest, Condition23MarginVanishesAtAlpha1Min) {
  NlsefGains nl;
  nl.alpha1 = condition23_alpha1_min(nl, 30.0, 4.0);
  EXPECT_NEAR(condition23_margin(nl, 30.0, 4.0), 0.0, 1e-12);
  nl.alpha1 = 20.0;
  EXPECT_NEAR(condition23_margin(nl, 30.0, 4.0), 20.0 * 2.0 - 30.0, 1e-12);
}

// Interval gains: the margin over a box of α1 contains the margin at every α1 of the box, and
// V3' over boxes of (α1, ζ) contains the double value at their points.
TEST(InnerLoopLyapunovTest, IntervalGainsEncloseEveryPointOfTheBox) {
  NlsefGainsOf<Interval> box;
  box.alpha1 = Interval(10.0, 20.0);
  const Interval m = condition23_margin(box, Interval(30.0), Interval(4.0));
  EsoGainsOf<Interval> eso_box;
  eso_box.beta1 = Interval(1.0e3, 2.0e3);
  for (double a : {10.0, 12.5, 17.0, 20.0}) {
    NlsefGains nl;
    nl.alpha1 = a;
    const double point = condition23_margin(nl, 30.0, 4.0);
    EXPECT_LE(m.lo(), point);
    EXPECT_GE(m.hi(), point);
    for (double b1 : {1.0e3, 1.5e3, 2.0e3}) {
      EsoGains eso;
      eso.beta1 = b1;
      const double v = inner_loop_v3_dot_closed_form(eso, nl, 0.3, 1.2, -0.01);
      const Interval vi = inner_loop_v3_dot_closed_form(eso_box, box, Interval(0.3), Interval(1.2),
                                                        Interval(-0.01));
      EXPECT_LE(vi.lo(), v);
      EXPECT_GE(vi.hi(), v);
    }
  }
}

}  // namespace
}  // namespace qc
