// SPDX-License-Identifier: MIT
#include "quadcert/control/eso.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/interval.h"
#include "scalar_test_util.h"

namespace qc {
namespace {

// The condition of [30]: β2 > ¾β1². Table 2's roll gains (β1 = 1400, β2 = 29000) violate it
// by far (¾·1400² = 1.47e6); β2 = 1.5e6 satisfies it. Values are exact in binary.
TEST(EsoTest, ConditionMarginIsBeta2MinusThreeQuartersBeta1Squared) {
  EsoGains g;
  EXPECT_EQ(eso_condition_bound(g.beta1), 1470000.0);
  EXPECT_EQ(eso_condition_margin(g), 29000.0 - 1470000.0);
  g.beta2 = 1.5e6;
  EXPECT_GT(eso_condition_margin(g), 0.0);
  EsoGainsOf<Interval> box;
  box.beta1 = Interval(1000.0, 2000.0);
  box.beta2 = Interval(1.0e6, 2.0e6);
  const Interval m = eso_condition_margin(box);
  EXPECT_EQ(m.lo(), 1.0e6 - 3.0e6);
  EXPECT_EQ(m.hi(), 2.0e6 - 0.75e6);
}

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

// ---------------------------------------------------------------------------------------------
// The ESO error system (18)-(19) and its Euler map: one template, run on double, AutoDiff and
// Interval (states of that scalar, double gains).

template <class S>
class EsoErrorTypedTest : public ::testing::Test {};
using Scalars = ::testing::Types<double, AutoDiff, Interval>;
TYPED_TEST_SUITE(EsoErrorTypedTest, Scalars);

/// Points on both sides of the fal knee δ1 = 0.01 and of zero.
constexpr double kE1Points[] = {-0.3, -0.01, -0.004, 0.0, 0.002, 0.01, 0.25};

TYPED_TEST(EsoErrorTypedTest, PointValuesAgreeWithTheDoubleInstantiation) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  const EsoGains g{};
  for (double e1 : kE1Points) {
    const double e2 = 0.7, omega = -40.0, T = 1e-3;
    const auto d = eso_error_rhs(g, e1, e2, omega);
    const auto ds = eso_error_rhs(g, Ops::make(e1), Ops::make(e2), Ops::make(omega));
    EXPECT_TRUE(Ops::encloses(ds[0], d[0])) << e1;
    EXPECT_TRUE(Ops::encloses(ds[1], d[1])) << e1;
    const auto m = eso_error_euler_step(g, T, e1, e2, omega);
    const auto ms =
        eso_error_euler_step(g, Ops::make(T), Ops::make(e1), Ops::make(e2), Ops::make(omega));
    EXPECT_TRUE(Ops::encloses(ms[0], m[0])) << e1;
    EXPECT_TRUE(Ops::encloses(ms[1], m[1])) << e1;
  }
}

TYPED_TEST(EsoErrorTypedTest, OriginIsAnEquilibriumWithoutOmega) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  const auto d = eso_error_rhs(EsoGains{}, Ops::make(0.0), Ops::make(0.0), Ops::make(0.0));
  EXPECT_TRUE(Ops::encloses(d[0], 0.0));
  EXPECT_TRUE(Ops::encloses(d[1], 0.0));
}

TYPED_TEST(EsoErrorTypedTest, OdeintFunctorIsTheFreeFunction) {
  using S = TypeParam;
  using Ops = test::ScalarOps<S>;
  const EsoErrorSystem<double, double (*)(double)> sys{EsoGains{},
                                                       [](double t) { return 3.0 * t; }};
  const std::array<S, 2> e{Ops::make(0.05), Ops::make(-2.0)};
  std::array<S, 2> de{};
  sys(e, de, 2.0);
  const auto d = eso_error_rhs(EsoGains{}, 0.05, -2.0, 6.0);
  EXPECT_TRUE(Ops::encloses(de[0], d[0]));
  EXPECT_TRUE(Ops::encloses(de[1], d[1]));
}

// The derivatives of (18)-(19), by hand: ∂ė1/∂(e1, e2) = (-β1, 1); ∂ė2/∂e1 = -β2·fal'(e1), with
// fal' = δ1^(α-1) inside the knee and α|e1|^(α-1) outside; ∂ė2/∂e2 = 0, ∂ė2/∂ω = -1.
TEST(EsoErrorTest, AutoDiffJacobianIsTheHandDerivative) {
  const EsoGains g{};
  for (double e1 : {0.004, -0.25}) {
    const AutoDiff x1 = make_variable(e1, 3, 0), x2 = make_variable(0.3, 3, 1),
                   w = make_variable(5.0, 3, 2);
    const auto d = eso_error_rhs(g, x1, x2, w);
    const double fal_slope =
        std::abs(e1) <= g.delta1 ? 1.0 / std::sqrt(g.delta1) : 0.5 / std::sqrt(std::abs(e1));
    EXPECT_DOUBLE_EQ(d[0].derivatives()[0], -g.beta1);
    EXPECT_DOUBLE_EQ(d[0].derivatives()[1], 1.0);
    EXPECT_DOUBLE_EQ(d[0].derivatives()[2], 0.0);
    EXPECT_NEAR(d[1].derivatives()[0], -g.beta2 * fal_slope, 1e-9 * g.beta2 * fal_slope);
    EXPECT_DOUBLE_EQ(d[1].derivatives()[1], 0.0);
    EXPECT_DOUBLE_EQ(d[1].derivatives()[2], -1.0);
  }
}

// The Euler map's Jacobian at the origin is I + T·A with A the linear-region matrix
// [[-β1, 1], [-β2/√δ1, 0]]: the map estimators/discrete_stability analyses.
TEST(EsoErrorTest, EulerMapJacobianIsIdentityPlusTA) {
  const EsoGains g{};
  const double T = 1e-3;
  const auto m =
      eso_error_euler_step(g, T, make_variable(0.0, 2, 0), make_variable(0.0, 2, 1), 0.0);
  EXPECT_DOUBLE_EQ(m[0].derivatives()[0], 1.0 - T * g.beta1);
  EXPECT_DOUBLE_EQ(m[0].derivatives()[1], T);
  EXPECT_NEAR(m[1].derivatives()[0], -T * g.beta2 / std::sqrt(g.delta1), 1e-9);
  EXPECT_DOUBLE_EQ(m[1].derivatives()[1], 1.0);
}

// Gains of the AD scalar: ∂ė1/∂β1 = -e1 and ∂ė2/∂β2 = -fal(e1).
TEST(EsoErrorTest, DerivativesWithRespectToGains) {
  EsoGainsOf<AutoDiff> g = EsoGains{}.cast<AutoDiff>();
  g.beta1 = make_variable(1.4e3, 2, 0);
  g.beta2 = make_variable(2.9e4, 2, 1);
  const double e1 = 0.09;
  const auto d = eso_error_rhs(g, e1, 0.2, 0.0);
  EXPECT_DOUBLE_EQ(d[0].derivatives()[0], -e1);
  EXPECT_NEAR(d[1].derivatives()[1], -std::sqrt(e1), 1e-15);
  EXPECT_EQ(d[0].value(), eso_error_rhs(EsoGains{}, e1, 0.2, 0.0)[0]);
}

// Interval states: the enclosure over a box contains the double value at random points of it.
TEST(EsoErrorTest, IntervalEnclosureContainsSampledPoints) {
  const EsoGains g{};
  const Interval e1(-0.02, 0.05), e2(-1.0, 0.5), w(-30.0, 30.0);
  const auto d = eso_error_rhs(g, e1, e2, w);
  const auto m = eso_error_euler_step(g, 1e-3, e1, e2, w);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = e1.lo() + u(rng) * e1.width(), b = e2.lo() + u(rng) * e2.width(),
                 c = w.lo() + u(rng) * w.width();
    const auto p = eso_error_rhs(g, a, b, c);
    ASSERT_TRUE(d[0].contains(p[0]) && d[1].contains(p[1])) << a << " " << b << " " << c;
    const auto q = eso_error_euler_step(g, 1e-3, a, b, c);
    ASSERT_TRUE(m[0].contains(q[0]) && m[1].contains(q[1])) << a << " " << b << " " << c;
  }
}

// The stateful ESO on AutoDiff computes the same values as the double one (same operations).
TEST(EsoTest, AutoDiffObserverMatchesDoubleObserver) {
  NonlinearEso eso(EsoGains{}, 1e-3);
  NonlinearEsoOf<AutoDiff> ad(EsoGains{}.cast<AutoDiff>(), AutoDiff(1e-3));
  for (int k = 0; k < 500; ++k) {
    const double x1 = std::sin(0.01 * k), u = 0.001 * std::cos(0.02 * k);
    eso.update(x1, u);
    ad.update(AutoDiff(x1), AutoDiff(u));
  }
  EXPECT_EQ(ad.z1().value(), eso.z1());
  EXPECT_EQ(ad.z2().value(), eso.z2());
}

}  // namespace
}  // namespace qc
