// SPDX-License-Identifier: MIT
#include "quadcert/model/fal_affine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace qc {
namespace {

// fal on an affine form over one symbol encloses fal at every point of the form, on both sides
// of the breakpoint and across it (the mean-value linearisation with fal's slope range).
TEST(FalAffineTest, EnclosesFalAtEveryPointAcrossTheBreakpoint) {
  const double alpha = 0.5, delta = 0.01;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double centre : {0.0, 0.004, 0.01, 0.03, -0.2}) {
    for (double radius : {1e-4, 5e-3, 0.05}) {
      const std::vector<std::array<double, 1>> g{{radius}};
      const AffineForm e = AffineForm::of(centre, g, 0);
      const AffineForm f = fal(e, alpha, delta);
      for (int k = 0; k < 200; ++k) {
        const double eps = unit(rng);
        const double exact = fal(centre + radius * eps, alpha, delta);
        const double lin = f.centre() + f.coefficient(0) * eps;
        EXPECT_LE(std::fabs(exact - lin), f.private_radius() + 1e-15)
            << centre << " " << radius << " " << eps;
      }
    }
  }
}

// Inside the linear branch fal is e/δ^(1-α): the form is exact up to rounding.
TEST(FalAffineTest, IsExactInTheLinearBranch) {
  const std::vector<std::array<double, 1>> g{{0.002}};
  const AffineForm f = fal(AffineForm::of(0.001, g, 0), 0.5, 0.01);
  EXPECT_NEAR(f.coefficient(0), 0.002 * 10.0, 1e-12);
  EXPECT_LT(f.private_radius(), 1e-12);
}

TEST(FalAffineTest, BreakpointMustBeAConstant) {
  const std::vector<std::array<double, 1>> g{{0.002}};
  const AffineForm e = AffineForm::of(0.001, g, 0);
  EXPECT_THROW(fal(e, 0.5, e), InvalidInput);
  EXPECT_NO_THROW(fal(e, 0.5, AffineForm(0.01)));
}

}  // namespace
}  // namespace qc
