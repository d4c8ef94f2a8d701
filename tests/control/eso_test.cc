// SPDX-License-Identifier: MIT
#include "control/eso.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

// GIVEN the plant ẋ1 = f + b0 u with a constant f and u = 0, sampled at T = 1 ms (x1 exact:
// x1 = f·t), WHEN the ESO runs with Table 2's roll gains, THEN z2 -> f and z1 -> x1. The
// estimate is unbiased for a constant f: at a fixed point of the discrete map, fal(e1) = 0 so
// e1 = 0, and then z2 = f. After 2 s the transient is long gone.
TEST(EsoTest, ConvergesToConstantDisturbance) {
  const EsoGains g{};  // β1 = 1400, β2 = 2.9e4, b0 = 500, δ1 = 0.01
  const double T = 1e-3, f = 3.0;
  NonlinearEso eso(g, T);
  for (int k = 0; k < 2000; ++k) eso.update(f * k * T, 0.0);
  EXPECT_NEAR(eso.z2(), f, 1e-6);
  EXPECT_NEAR(eso.z1(), f * 2000 * T, 1e-6);
}

TEST(EsoTest, InputEntersThroughB0) {
  // With f = 0 and a constant input u, ẋ1 = b0 u: the ESO must attribute nothing to f.
  const EsoGains g{};
  const double T = 1e-3, u = 0.002;  // b0 u = 1 rad/s²
  NonlinearEso eso(g, T);
  for (int k = 0; k < 2000; ++k) eso.update(g.b0 * u * k * T, u);
  EXPECT_NEAR(eso.z2(), 0.0, 1e-6);
}

TEST(EsoTest, OneStepIsForwardEulerOfEquations16And17) {
  EsoGains g{};
  NonlinearEso eso(g, 1e-3);
  eso.reset(0.5, -1.0);
  eso.update(0.3, 0.01);
  const double e1 = 0.5 - 0.3;
  EXPECT_NEAR(eso.z1(), 0.5 + 1e-3 * (-1.0 - g.beta1 * e1 + g.b0 * 0.01), 1e-15);
  EXPECT_NEAR(eso.z2(), -1.0 + 1e-3 * (-g.beta2 * std::sqrt(e1)), 1e-15);
}

TEST(EsoTest, InvalidGainsAreRejected) {
  EsoGains g{};
  g.beta2 = -1.0;
  EXPECT_THROW(NonlinearEso(g, 1e-3), std::invalid_argument);
  EXPECT_THROW(NonlinearEso(EsoGains{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace qc
