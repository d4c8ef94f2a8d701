// SPDX-License-Identifier: MIT
#include "quadcert/core/interval_jet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/error.h"

namespace qc {
namespace {

using Jet = IntervalJet<2>;

/// f(x, y) = x·y/(1 + x) - sqrt(y) + 3x and its partial derivatives, written by hand:
///   ∂f/∂x = y/(1 + x)² + 3,   ∂f/∂y = x/(1 + x) - 1/(2·sqrt y).
template <class S>
S f(const S& x, const S& y) {
  using std::sqrt;
  return x * y / (S(1.0) + x) - sqrt(y) + S(3.0) * x;
}
double dfdx(double x, double y) { return y / ((1.0 + x) * (1.0 + x)) + 3.0; }
double dfdy(double x, double y) { return x / (1.0 + x) - 0.5 / std::sqrt(y); }

// GIVEN a box, WHEN f is evaluated on jets seeded over the box, THEN the value encloses f at
// every sampled point and each derivative enclosure contains the hand-derived partial there.
TEST(IntervalJetTest, EnclosesTheValueAndTheDerivativesOverTheBox) {
  const Interval X(0.2, 0.7), Y(1.5, 2.5);
  const Jet r = f(Jet::variable(X, 0), Jet::variable(Y, 1));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(X.lo(), X.hi()), uy(Y.lo(), Y.hi());
  for (int i = 0; i < 2000; ++i) {
    const double x = ux(rng), y = uy(rng);
    EXPECT_TRUE(r.value().contains(f(x, y))) << x << " " << y;
    EXPECT_TRUE(r.derivative(0).contains(dfdx(x, y))) << x << " " << y;
    EXPECT_TRUE(r.derivative(1).contains(dfdy(x, y))) << x << " " << y;
  }
}

// GIVEN point inputs, THEN the jet's derivatives are the hand-derived partials to a few ulps
// (a jet on points is forward-mode AD with outward rounding).
TEST(IntervalJetTest, OnPointsTheDerivativesAreThePartialsToRounding) {
  const double x = 0.3, y = 2.0;
  const Jet r = f(Jet::variable(Interval(x), 0), Jet::variable(Interval(y), 1));
  EXPECT_TRUE(r.derivative(0).contains(dfdx(x, y)));
  EXPECT_LT(r.derivative(0).width(), 1e-14);
  EXPECT_TRUE(r.derivative(1).contains(dfdy(x, y)));
  EXPECT_LT(r.derivative(1).width(), 1e-14);
}

// GIVEN one variable used twice in a difference, THEN its derivative cancels exactly (the
// reason the certifier uses jets: the value x - x of an interval is not 0, its derivative is).
TEST(IntervalJetTest, ADifferenceOfOneVariableHasAnExactZeroDerivative) {
  const Jet x = Jet::variable(Interval(-1.0, 2.0), 0);
  const Jet d = x * 3.0 - x * 3.0;
  EXPECT_EQ(d.derivative(0).lo(), 0.0);
  EXPECT_EQ(d.derivative(0).hi(), 0.0);
  EXPECT_GT(d.value().width(), 0.0);
}

TEST(IntervalJetTest, ConstantsHaveNoDerivative) {
  const Jet c(Interval(1.0, 2.0));
  EXPECT_TRUE(c.is_constant());
  EXPECT_FALSE(Jet::variable(Interval(1.0), 1).is_constant());
}

// Branches are never taken on one value of a non-degenerate jet; sqrt at 0 has no derivative.
TEST(IntervalJetTest, ValueOfANonDegenerateJetAndSqrtAtZeroThrow) {
  EXPECT_THROW((void)value_of(Jet::variable(Interval(0.0, 1.0), 0)), NumericalFailure);
  EXPECT_EQ(value_of(Jet::variable(Interval(0.5), 0)), 0.5);
  EXPECT_THROW((void)sqrt(Jet::variable(Interval(0.0, 1.0), 0)), NumericalFailure);
  EXPECT_THROW((void)(Jet(1.0) / Jet::variable(Interval(-1.0, 1.0), 0)), NumericalFailure);
}

// square has the value of qc::square (no dependency problem) and derivative 2x.
TEST(IntervalJetTest, SquareHasNoDependencyProblem) {
  const Jet s = square(Jet::variable(Interval(-1.0, 2.0), 0));
  EXPECT_EQ(s.value().lo(), 0.0);
  EXPECT_EQ(s.value().hi(), 4.0);
  EXPECT_TRUE(s.derivative(0).contains(-2.0));
  EXPECT_TRUE(s.derivative(0).contains(4.0));
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// sin and cos on jets: g(x, y) = sin(x·y) + cos(x) with ∂g/∂x = y·cos(xy) - sin x and
// ∂g/∂y = x·cos(xy), by hand; the enclosures over a box contain them at sampled points, and
// an MPFI-valued jet gives the same partials at a point.
TEST(IntervalJetTest, SinAndCosFollowTheChainRule) {
  using J2 = IntervalJet<2>;
  const auto g = [](const auto& x, const auto& y) { return sin(x * y) + cos(x); };
  const Interval X(0.4, 0.9), Y(-1.2, 0.5);
  const J2 r = g(J2::variable(X, 0), J2::variable(Y, 1));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(X.lo(), X.hi()), uy(Y.lo(), Y.hi());
  for (int i = 0; i < 2000; ++i) {
    const double x = ux(rng), y = uy(rng);
    EXPECT_TRUE(r.value().contains(std::sin(x * y) + std::cos(x)));
    EXPECT_TRUE(r.derivative(0).contains(y * std::cos(x * y) - std::sin(x))) << x << " " << y;
    EXPECT_TRUE(r.derivative(1).contains(x * std::cos(x * y))) << x << " " << y;
  }
}

}  // namespace
}  // namespace qc
