// SPDX-License-Identifier: MIT
#include "quadcert/falsify/disturbance_class.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/error.h"

namespace qc {
namespace {

DisturbanceClass make(DisturbanceClassKind k) {
  DisturbanceClass c;
  c.kind = k;
  c.bound = 2.0;
  c.rate_bound = 1.5;
  c.pieces = 5;
  c.sinusoids = 2;
  c.frequency_lo_hz = 0.2;
  c.frequency_hi_hz = 3.0;
  c.horizon_s = 10.0;
  c.validate();
  return c;
}

std::vector<double> random_member(const DisturbanceClass& c, std::mt19937_64& rng) {
  const auto lo = c.lower(), hi = c.upper();
  std::vector<double> p(lo.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    p[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return p;
}

TEST(DisturbanceClassTest, EmptyOrInvertedBoundsAreInvalidInputNamingTheKey) {
  DisturbanceClass c;
  c.bound = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("bound"), std::string::npos);
  }
  c = make(DisturbanceClassKind::kSinusoids);
  c.frequency_hi_hz = 0.1;  // below frequency_lo_hz
  EXPECT_THROW(c.validate(), InvalidInput);
  c = make(DisturbanceClassKind::kPiecewiseLinear);
  c.rate_bound = -1.0;
  EXPECT_THROW(c.validate(), InvalidInput);
  c = make(DisturbanceClassKind::kPiecewiseConstant);
  c.pieces = 0;
  EXPECT_THROW(c.validate(), InvalidInput);
}

TEST(DisturbanceClassTest, PiecesAndSinusoidsAreBoundedNamingTheLimit) {
  DisturbanceClass c = make(DisturbanceClassKind::kPiecewiseConstant);
  c.pieces = kMaxDisturbancePieces;
  EXPECT_NO_THROW(c.validate());
  c.pieces = 100000000;  // grew to about 24 GB before it was bounded
  try {
    c.validate();
    FAIL() << "pieces = 1e8 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("pieces = 100000000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("10000"), std::string::npos) << e.what();
  }
  c = make(DisturbanceClassKind::kSinusoids);
  c.sinusoids = kMaxDisturbanceSinusoids + 1;
  EXPECT_THROW(c.validate(), InvalidInput);
}

TEST(DisturbanceClassTest, ParametersOutsideTheBoxOrOfWrongLengthAreRejected) {
  const DisturbanceClass c = make(DisturbanceClassKind::kPiecewiseConstant);
  EXPECT_THROW(Disturbance(c, {0.0, 0.0}), InvalidInput);
  EXPECT_THROW(Disturbance(c, {0.0, 0.0, 3.0, 0.0, 0.0}), InvalidInput);
}

TEST(DisturbanceClassTest, EveryMemberSatisfiesTheClassBounds) {
  std::mt19937_64 rng(11);
  for (auto k : {DisturbanceClassKind::kPiecewiseConstant, DisturbanceClassKind::kPiecewiseLinear,
                 DisturbanceClassKind::kSinusoids}) {
    const DisturbanceClass c = make(k);
    for (int trial = 0; trial < 50; ++trial) {
      const Disturbance d(c, random_member(c, rng));
      constexpr double kDt = 1e-3;
      for (double t = 0.0; t + kDt <= c.horizon_s; t += kDt) {
        ASSERT_LE(std::abs(d.value(t)), c.amplitude_bound() + 1e-12) << to_string(k);
        if (k == DisturbanceClassKind::kPiecewiseLinear) {
          ASSERT_LE(std::abs(d.value(t + kDt) - d.value(t)) / kDt, c.rate_bound * (1.0 + 1e-9));
        }
      }
    }
  }
}

TEST(DisturbanceClassTest, IntegralsAreTheAntiderivativesOfTheSignal) {
  // d/dt integral = value and d/dt integral2 = integral, by central differences (the
  // integrals are piecewise polynomials or sinusoids, so the difference error is O(h²)).
  std::mt19937_64 rng(5);
  for (auto k : {DisturbanceClassKind::kPiecewiseConstant, DisturbanceClassKind::kPiecewiseLinear,
                 DisturbanceClassKind::kSinusoids}) {
    const DisturbanceClass c = make(k);
    const Disturbance d(c, random_member(c, rng));
    EXPECT_EQ(d.integral(0.0), 0.0);
    EXPECT_EQ(d.integral2(0.0), 0.0);
    constexpr double kH = 1e-5;
    for (double t = 0.13; t < c.horizon_s - 0.1; t += 0.37) {
      EXPECT_NEAR((d.integral(t + kH) - d.integral(t - kH)) / (2 * kH), d.value(t), 1e-6);
      EXPECT_NEAR((d.integral2(t + kH) - d.integral2(t - kH)) / (2 * kH), d.integral(t), 1e-6);
    }
  }
}

TEST(DisturbanceClassTest, PiecewiseLinearReachesEverySlopeLimitedFunction) {
  // Pieces of 2 s. Node 1 = clamp(0 + 1.5·2, -2, 2) = 2: piece 0 rises with slope 1 <= R.
  DisturbanceClass c = make(DisturbanceClassKind::kPiecewiseLinear);
  const Disturbance d(c, {0.0, 1.5, 1.5, 1.5, 1.5, 1.5});
  EXPECT_DOUBLE_EQ(d.value(1.0), 1.0);
  EXPECT_DOUBLE_EQ(d.value(2.0), 2.0);
  // Slopes (v_{i+1} - v_i)/Δ reproduce a given slope-limited function: nodes 0.5, -0.5, 1.
  const Disturbance e(c, {0.5, -0.5, 0.75, 0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(e.value(2.0), -0.5);
  EXPECT_DOUBLE_EQ(e.value(4.0), 1.0);
  EXPECT_DOUBLE_EQ(d.value(9.0), 2.0);
}

TEST(DisturbanceClassTest, ValueOnPieceUsesTheGivenPieceAtABoundary) {
  const DisturbanceClass c = make(DisturbanceClassKind::kPiecewiseConstant);  // pieces of 2 s
  const Disturbance d(c, {1.0, -1.0, 0.5, 0.0, 2.0});
  EXPECT_EQ(d.value(2.0), -1.0);                // right-continuous
  EXPECT_EQ(d.value_on_piece(2.0, 1.99), 1.0);  // the step inside piece 0 ends at 2 s
}

}  // namespace
}  // namespace qc
