// SPDX-License-Identifier: MIT
#include "core/autodiff.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

// Each function's AD derivative against its analytic derivative, at points of its domain.
TEST(AutoDiffTest, DerivativesOfEveryFunctionMatchTheAnalyticOnes) {
  using std::abs, std::asin, std::atan, std::cos, std::exp, std::log, std::log1p, std::pow,
      std::sin, std::sqrt;
  for (double v : {-0.7, -0.2, 0.3, 0.9}) {
    const AutoDiff x = make_variable(v, 1, 0);
    EXPECT_DOUBLE_EQ(sin(x).derivatives()(0), std::cos(v));
    EXPECT_DOUBLE_EQ(cos(x).derivatives()(0), -std::sin(v));
    EXPECT_DOUBLE_EQ(asin(x).derivatives()(0), 1.0 / std::sqrt(1.0 - v * v));
    EXPECT_DOUBLE_EQ(atan(x).derivatives()(0), 1.0 / (1.0 + v * v));
    EXPECT_DOUBLE_EQ(exp(x).derivatives()(0), std::exp(v));
    EXPECT_DOUBLE_EQ(log1p(x).derivatives()(0), 1.0 / (1.0 + v));
    EXPECT_DOUBLE_EQ(log1p(x).value(), std::log1p(v));
    EXPECT_DOUBLE_EQ(abs(x).derivatives()(0), v > 0 ? 1.0 : -1.0);
    EXPECT_DOUBLE_EQ(square(x).derivatives()(0), 2.0 * v);
    const AutoDiff a = abs(x);
    EXPECT_DOUBLE_EQ(sqrt(a).derivatives()(0),
                     (v > 0 ? 1.0 : -1.0) * 0.5 / std::sqrt(std::fabs(v)));
    EXPECT_DOUBLE_EQ(log(a).derivatives()(0), 1.0 / v);
    EXPECT_DOUBLE_EQ(pow(a, 0.25).derivatives()(0),
                     (v > 0 ? 1.0 : -1.0) * 0.25 * std::pow(std::fabs(v), -0.75));
    EXPECT_NEAR(pow(x, 3).derivatives()(0), 3.0 * v * v, 1e-15);
  }
}

TEST(AutoDiffTest, Atan2HasBothPartialDerivatives) {
  const double yv = 0.4, xv = -1.3;
  const AutoDiff y = make_variable(yv, 2, 0), x = make_variable(xv, 2, 1);
  const AutoDiff a = atan2(y, x);
  const double r2 = xv * xv + yv * yv;
  EXPECT_DOUBLE_EQ(a.value(), std::atan2(yv, xv));
  EXPECT_NEAR(a.derivatives()(0), xv / r2, 1e-15);   // ∂/∂y = x / r²
  EXPECT_NEAR(a.derivatives()(1), -yv / r2, 1e-15);  // ∂/∂x = -y / r²
}

TEST(AutoDiffTest, FixedSizeScalarGivesTheSameDerivativesAsTheDynamicOne) {
  const double v0 = 0.3, v1 = -1.1;
  const AutoDiffN<2> a0 = make_variable_n<2>(v0, 0), a1 = make_variable_n<2>(v1, 1);
  const AutoDiff d0 = make_variable(v0, 2, 0), d1 = make_variable(v1, 2, 1);
  const AutoDiffN<2> fa = atan(a0 * a1) + log1p(square(a0)) * sin(a1);
  const AutoDiff fd = atan(d0 * d1) + log1p(square(d0)) * sin(d1);
  EXPECT_EQ(fa.value(), fd.value());
  EXPECT_EQ(fa.derivatives()(0), fd.derivatives()(0));
  EXPECT_EQ(fa.derivatives()(1), fd.derivatives()(1));
  EXPECT_EQ(value_of(fa), fa.value());
  // The derivative vector is a fixed-size member (no heap): the object holds the 2 derivatives.
  static_assert(AutoDiffN<2>::DerType::SizeAtCompileTime == 2);
  static_assert(sizeof(AutoDiffN<2>) >= 3 * sizeof(double));
}

}  // namespace
}  // namespace qc
