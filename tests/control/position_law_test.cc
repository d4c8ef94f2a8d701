// SPDX-License-Identifier: MIT
#include "quadcert/control/position_law.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/autodiff.h"

namespace qc {
namespace {

const PositionAxisGains kTable1X{5.0, 0.5, 2.3, 7.5};

TEST(PositionLawTest, ZeroErrorGivesTheFeedforward) {
  EXPECT_DOUBLE_EQ(position_virtual_control(kTable1X, 0.0, 0.0, 0.37), 0.37);
}

TEST(PositionLawTest, MatchesEquation9AtAKnownPoint) {
  // τ = -m atan(k e1 + l e2) - n atan(l e2) + a; e1 = 0.1, e2 = -0.02:
  // k e1 + l e2 = 0.23 - 0.15 = 0.08, l e2 = -0.15.
  const double expected = -5.0 * std::atan(0.08) - 0.5 * std::atan(-0.15);
  EXPECT_NEAR(position_virtual_control(kTable1X, 0.1, -0.02, 0.0), expected, 1e-15);
}

TEST(PositionLawTest, SaturationBoundHoldsForLargeErrors) {
  const double bound = kTable1X.saturation_bound();  // (m + n) π/2
  EXPECT_NEAR(bound, 5.5 * kPi / 2.0, 1e-15);
  for (double e1 : {-1e6, -10.0, 0.0, 10.0, 1e6}) {
    for (double e2 : {-1e6, -3.0, 0.0, 3.0, 1e6}) {
      EXPECT_LT(std::abs(position_virtual_control(kTable1X, e1, e2, 0.0)), bound);
    }
  }
  // And it is approached: both arctans saturate with the same sign.
  EXPECT_GT(std::abs(position_virtual_control(kTable1X, 1e9, 1e9, 0.0)), bound * (1 - 1e-8));
}

TEST(PositionLawTest, WithTable1GainsTheVerticalCommandCannotReachFreeFall) {
  // (m3 + n3) π/2 = 8.64 < g = 9.81: τ3 + g > 0 for every state when z̈^d = 0, the
  // "fully actuated" property the paper attributes to the saturation.
  const PositionGains g{};
  EXPECT_LT(g.axis[2].saturation_bound(), 9.81);
}

TEST(PositionLawTest, AutoDiffGradientIsTheAnalyticOne) {
  // ∂τ/∂e1 = -m k/(1+s²), ∂τ/∂e2 = -m l/(1+s²) - n l/(1+w²), s = k e1 + l e2, w = l e2.
  const AutoDiff e1 = make_variable(0.1, 2, 0), e2 = make_variable(-0.02, 2, 1);
  const AutoDiff tau = position_virtual_control(kTable1X, e1, e2, 0.0);
  const double s = 0.08, w = -0.15;
  EXPECT_NEAR(tau.derivatives()[0], -5.0 * 2.3 / (1 + s * s), 1e-12);
  EXPECT_NEAR(tau.derivatives()[1], -5.0 * 7.5 / (1 + s * s) - 0.5 * 7.5 / (1 + w * w), 1e-12);
}

TEST(PositionLawTest, NonPositiveGainsAreRejected) {
  PositionGains g{};
  g.axis[1].k = 0.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("position.y.k"), std::string::npos);
  }
}

}  // namespace
}  // namespace qc
