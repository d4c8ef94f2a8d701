// SPDX-License-Identifier: MIT
#include "quadcert/core/autodiff.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "quadcert/core/error.h"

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

// A constant (empty derivative vector) against a variable x seeded as the 2nd of 2: every
// binary operation in both orders, with the analytic derivative of each result w.r.t. x.
TEST(AutoDiffTest, ConstantsMixWithVariablesInEveryBinaryOperation) {
  const double cv = 0.7, xv = -1.3;
  const AutoDiff c(cv), x = make_variable(xv, 2, 1);
  ASSERT_TRUE(c.is_constant());
  const auto check = [](const AutoDiff& r, double value, double d_dx, const char* what) {
    EXPECT_DOUBLE_EQ(r.value(), value) << what;
    ASSERT_EQ(r.derivatives().size(), 2) << what;
    EXPECT_EQ(r.derivative(0), 0.0) << what;
    EXPECT_DOUBLE_EQ(r.derivative(1), d_dx) << what;
  };
  check(c + x, cv + xv, 1.0, "c + x");
  check(x + c, xv + cv, 1.0, "x + c");
  check(c - x, cv - xv, -1.0, "c - x");
  check(x - c, xv - cv, 1.0, "x - c");
  check(c * x, cv * xv, cv, "c * x");
  check(x * c, xv * cv, cv, "x * c");
  check(c / x, cv / xv, -cv / (xv * xv), "c / x");
  check(x / c, xv / cv, 1.0 / cv, "x / c");
  const double r2 = cv * cv + xv * xv;
  check(atan2(c, x), std::atan2(cv, xv), -cv / r2, "atan2(c, x)");
  check(atan2(x, c), std::atan2(xv, cv), cv / r2, "atan2(x, c)");
  AutoDiff a = c;
  a += x;
  check(a, cv + xv, 1.0, "c += x");
  a = c;
  a -= x;
  check(a, cv - xv, -1.0, "c -= x");
  a = c;
  a *= x;
  check(a, cv * xv, cv, "c *= x");
  a = c;
  a /= x;
  check(a, cv / xv, -cv / (xv * xv), "c /= x");
  // With plain doubles on either side.
  check(2.0 * x + 1.0, 2.0 * xv + 1.0, 2.0, "2x + 1");
  check(1.0 - x / 4.0, 1.0 - xv / 4.0, -0.25, "1 - x/4");
  check(3.0 / x, 3.0 / xv, -3.0 / (xv * xv), "3 / x");
  check(-x, -xv, -1.0, "-x");
}

// Every function of a constant is a constant with the function's value; two constants combine
// into a constant.
TEST(AutoDiffTest, FunctionsOfConstantsAreConstants) {
  using std::abs, std::acos, std::asin, std::atan, std::cos, std::exp, std::log, std::log1p,
      std::pow, std::sin, std::sqrt, std::tan;
  const double v = 0.4;
  const AutoDiff c(v), d(-2.5);
  const std::array<std::pair<AutoDiff, double>, 13> cases{{
      {sin(c), std::sin(v)},
      {cos(c), std::cos(v)},
      {tan(c), std::tan(v)},
      {asin(c), std::asin(v)},
      {acos(c), std::acos(v)},
      {atan(c), std::atan(v)},
      {exp(c), std::exp(v)},
      {log(c), std::log(v)},
      {log1p(c), std::log1p(v)},
      {sqrt(c), std::sqrt(v)},
      {abs(d), 2.5},
      {pow(c, 0.25), std::pow(v, 0.25)},
      {square(c), v * v},
  }};
  for (const auto& [r, expected] : cases) {
    EXPECT_TRUE(r.is_constant());
    EXPECT_EQ(r.value(), expected);
  }
  EXPECT_TRUE((c * d + c / d - atan2(c, d)).is_constant());
}

// Unary functions of a variable that passes through constants keep the chain rule:
// f(x) = atan(c·x + k)·log1p(x²)/c - sqrt(c)·cos(x) against its central difference.
TEST(AutoDiffTest, MixedChainMatchesFiniteDifferences) {
  const double c = 1.7, k = -0.4;
  const auto f = [&](const auto& x) {
    using std::atan, std::cos, std::log1p, std::sqrt;
    using S = std::decay_t<decltype(x)>;
    const S cs(c), ks(k);  // constants of the scalar type (empty derivative vectors for AD)
    return atan(cs * x + ks) * log1p(square(x)) / cs - sqrt(cs) * cos(x);
  };
  for (double xv : {-1.1, 0.05, 0.8}) {
    const AutoDiff r = f(make_variable(xv, 1, 0));
    const double h = 1e-6;
    const double fd = (f(xv + h) - f(xv - h)) / (2 * h);
    EXPECT_DOUBLE_EQ(r.value(), f(xv));
    EXPECT_NEAR(r.derivative(0), fd, 1e-8);
  }
}

TEST(AutoDiffTest, TwoDerivativeSizesInOneOperationAreAnError) {
  const AutoDiff a = make_variable(1.0, 2, 0), b = make_variable(2.0, 3, 0);
  EXPECT_THROW(a + b, InvalidInput);
  EXPECT_THROW(a - b, InvalidInput);
  EXPECT_THROW(a * b, InvalidInput);
  EXPECT_THROW(a / b, InvalidInput);
  EXPECT_THROW(atan2(a, b), InvalidInput);
}

}  // namespace
}  // namespace qc
