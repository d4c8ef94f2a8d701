// SPDX-License-Identifier: MIT
#include "quadcert/model/fal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/autodiff.h"

namespace qc {
namespace {

// Values from the definition in the paper's Notations.
TEST(FalTest, LinearInsideTheBreakpoint) {
  // |e| <= δ: e / δ^(1-α); δ = 0.01, α = 0.5: δ^0.5 = 0.1.
  EXPECT_NEAR(fal(0.005, 0.5, 0.01), 0.05, 1e-15);
  EXPECT_NEAR(fal(-0.005, 0.5, 0.01), -0.05, 1e-15);
}

TEST(FalTest, PowerLawOutsideTheBreakpoint) {
  EXPECT_NEAR(fal(0.04, 0.5, 0.01), 0.2, 1e-15);
  EXPECT_NEAR(fal(-4.0, 0.5, 0.01), -2.0, 1e-15);
  EXPECT_NEAR(fal(8.0, 1.0 / 3.0, 0.0), 2.0, 1e-12);
}

TEST(FalTest, ContinuousAtTheBreakpoint) {
  const double d = 0.01;
  EXPECT_NEAR(fal(d, 0.5, d), std::pow(d, 0.5), 1e-15);
  EXPECT_NEAR(fal(std::nextafter(d, 1.0), 0.5, d), std::pow(d, 0.5), 1e-12);
}

TEST(FalTest, OddAndNonDecreasing) {
  double previous = fal(-2.0, 0.5, 0.01);
  for (double e = -2.0; e <= 2.0; e += 1e-3) {
    const double v = fal(e, 0.5, 0.01);
    EXPECT_NEAR(v, -fal(-e, 0.5, 0.01), 1e-15);
    EXPECT_GE(v, previous - 1e-15);
    previous = v;
  }
}

TEST(FalTest, ZeroBreakpointIsTheAnalysisForm) {
  // δ = 0 is |e|^α sign(e), used after (17); fal(0) = 0.
  EXPECT_EQ(fal(0.0, 0.5, 0.0), 0.0);
  EXPECT_NEAR(fal(0.25, 0.5, 0.0), 0.5, 1e-15);
}

TEST(FalTest, InverseUndoesFalOnBothBranches) {
  for (double e : {0.0, 1e-4, 0.01, 0.02, 0.5, 3.0}) {
    EXPECT_NEAR(fal_inverse_nonnegative(fal(e, 0.5, 0.01), 0.5, 0.01), e, 1e-12 * (1.0 + e));
  }
}

TEST(FalTest, AutoDiffDerivativeMatchesBranchSlopes) {
  // d/de fal = δ^(α-1) inside, α|e|^(α-1) outside.
  const AutoDiff inside = fal(make_variable(0.005, 1, 0), 0.5, 0.01);
  EXPECT_NEAR(inside.derivatives()[0], 10.0, 1e-12);
  const AutoDiff outside = fal(make_variable(0.25, 1, 0), 0.5, 0.01);
  EXPECT_NEAR(outside.value(), 0.5, 1e-15);
  EXPECT_NEAR(outside.derivatives()[0], 0.5 * std::pow(0.25, -0.5), 1e-12);
}

}  // namespace
}  // namespace qc
