// SPDX-License-Identifier: MIT
#include "certify/v1_decrease.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "certify/conditions.h"
#include "certify/region.h"
#include "core/error.h"
#include "lyapunov/position_lyapunov.h"

namespace qc {
namespace {

const PositionAxisGains kTable1X{5.0, 0.5, 2.3, 7.5};

/// Inputs of v1-decrease in inputs() order: m, n, k, l, r, R, D.
std::vector<Interval> box(const PositionAxisGains& g, Interval r, double r_outer, double d) {
  return {g.m, g.n, g.k, g.l, r, r_outer, d};
}

TEST(V1DecreaseTest, SupOverTheDisturbanceIsTheLargerOfTheTwoExtremeDisturbances) {
  // V1' is affine in d, so its sup over |d| <= D is at d = ±D (position_v1_dot_along).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double e1 = u(rng), e2 = u(rng), d = 0.7;
    const double a = position_error_accel(kTable1X, e1, e2);
    const double expected = std::max(position_v1_dot_along(kTable1X, e1, e2, a + d),
                                     position_v1_dot_along(kTable1X, e1, e2, a - d));
    EXPECT_NEAR(v1_dot_sup(kTable1X, e1, e2, d), expected, 1e-9 * (1.0 + std::fabs(expected)));
  }
}

TEST(V1DecreaseTest, WithoutDisturbanceTheAnnulusReachesDownToSmallRadiiForTableOne) {
  // D = 0: V1' = -l·q² - k·n·x̃2·atan(l·x̃2) < 0 away from the origin (Theorem 1, E6).
  const auto c = make_v1_decrease_condition("x");
  EXPECT_EQ(c->decide(box(kTable1X, Interval(0.05, 0.06), 5.0, 0.0)).verdict, Verdict::kCertified);
}

TEST(V1DecreaseTest, AnAnnulusHoldingTheConstantDisturbanceEquilibriumIsFalsified) {
  // On x̃2 = 0, q = m·atan(k·x̃1) and (*) = l·|q|·(D - |q|) > 0 while m·atan(k·|x̃1|) < D, i.e.
  // for 0 < |x̃1| < tan(D/m)/k = 0.02176 m (D = 0.25): the state (0.015, 0) of every annulus
  // with r <= 0.01 violates the claim.
  const auto c = make_v1_decrease_condition("x");
  const double d = 0.25;
  ASSERT_GT(std::tan(d / kTable1X.m) / kTable1X.k, 0.015);
  EXPECT_GT(v1_dot_sup(kTable1X, 0.015, 0.0, d), 0.0);
  PositionAxisGainsOf<Interval> g{Interval(5.0), Interval(0.5), Interval(2.2, 2.4),
                                  Interval(7.0, 8.0)};
  const std::vector<Interval> v{g.m, g.n, g.k, g.l, Interval(0.0, 0.01), 5.0, d};
  EXPECT_EQ(c->decide(v).verdict, Verdict::kFalsified);
}

TEST(V1DecreaseTest, NoCertifiedRadiusIsBelowTheConstantDisturbanceEquilibrium) {
  // The state (x̃1, 0) with x̃1 just below tan(D/m)/k has V1' > 0 under d = D (test above), so
  // a certified annulus must start above it: r* >= tan(D/m)/k.
  const auto c = make_v1_decrease_condition("x");
  RegionOptions o;
  const double d = 0.5;
  o.parameters = {{"v1_decrease.r", "", 0.0, 0.5}};
  o.fixed = {{"position.x.m", 5.0}, {"position.x.n", 0.5},        {"position.x.k", 2.3},
             {"position.x.l", 7.5}, {"v1_decrease.r_outer", 2.0}, {"v1_decrease.d_bound_m_s2", d}};
  o.max_depth = 6;
  o.min_relative_width = 1.0 / 64.0;
  const RegionResult r = certify_region(*c, o);
  const double equilibrium = std::tan(d / 5.0) / 2.3;
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict == Verdict::kCertified) {
      EXPECT_GE(leaf.box[0].lo(), equilibrium);
    }
  }
  EXPECT_GT(r.falsified_fraction, 0.0);
}

TEST(V1DecreaseTest, NoCertifiedBoxHoldsASampledPointWhereV1DotIsNotNegative) {
  const auto c = make_v1_decrease_condition("x");
  RegionOptions o;
  const double d = 0.25, r_outer = 3.0;
  o.parameters = {{"position.x.k", "", 1.5, 3.0},
                  {"position.x.l", "", 5.0, 9.0},
                  {"v1_decrease.r", "", 0.0, 2.0}};
  o.fixed = {{"position.x.m", 5.0},
             {"position.x.n", 0.5},
             {"v1_decrease.r_outer", r_outer},
             {"v1_decrease.d_bound_m_s2", d}};
  o.max_depth = 7;
  o.min_relative_width = 1.0 / 8.0;
  const RegionResult r = certify_region(*c, o);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long certified = 0, checked = 0;
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict != Verdict::kCertified) continue;
    ++certified;
    for (int i = 0; i < 40; ++i) {
      const auto at = [&](const Interval& x) { return x.lo() + u(rng) * (x.hi() - x.lo()); };
      const PositionAxisGains g{5.0, 0.5, at(leaf.box[0]), at(leaf.box[1])};
      const double rad = at(leaf.box[2]);
      // A state of the annulus rad <= max(|x̃1|, |x̃2|) <= R, either sign.
      double e1 = (2.0 * u(rng) - 1.0) * r_outer, e2 = (2.0 * u(rng) - 1.0) * r_outer;
      if (std::max(std::fabs(e1), std::fabs(e2)) < rad) e1 = std::copysign(rad, e1);
      const double v = v1_dot_sup(g, e1, e2, d);
      EXPECT_LT(v, 1e-9 * (1.0 + std::fabs(v))) << e1 << " " << e2;  // rounding margin
      ++checked;
    }
  }
  EXPECT_GT(certified, 0);
  EXPECT_GT(checked, 0);
}

TEST(V1DecreaseTest, TheUltimateBoundHoldsTheRSquareAndV1ExceedsItsLevelBeyondIt) {
  const PositionAxisGainsOf<Interval> g = kTable1X.cast<Interval>();
  const double r = 0.3;
  const V1UltimateBound u = v1_ultimate_bound(g, r, 20.0);
  ASSERT_TRUE(u.valid);
  // The corner (r, r) maximises V1 over the r-square (V1 is convex and increasing in |s|, |w|).
  EXPECT_GE(u.level_inner, position_v1(kTable1X, r, r));
  EXPECT_GE(u.max_abs_e1_m, r);
  EXPECT_GE(u.max_abs_e2_m_s, r);
  // Beyond the bound, V1 > level on the line |x̃1| = bound (sampled).
  for (int i = -200; i <= 200; ++i) {
    const double e2 = 0.05 * i;
    EXPECT_GT(position_v1(kTable1X, u.max_abs_e1_m, e2), u.level_inner);
    EXPECT_GT(position_v1(kTable1X, -u.max_abs_e1_m, e2), u.level_inner);
  }
}

TEST(V1DecreaseTest, BadRangesNameTheKeyAndTheAllowedRange) {
  const auto c = make_v1_decrease_condition("x");
  // Inputs in inputs() order: m, n, k, l, r, R, D.
  const std::vector<Interval> ok{5.0, 0.5, Interval(1.0, 3.0), 7.5, Interval(0.0, 1.0), 5.0, 0.25};
  const std::vector<std::string> keys{"position.x.m",
                                      "position.x.n",
                                      "position.x.k",
                                      "position.x.l",
                                      "v1_decrease.r",
                                      "v1_decrease.r_outer",
                                      "v1_decrease.d_bound_m_s2"};
  EXPECT_NO_THROW(c->check_values(ok));
  const auto expect_message = [&](const std::string& key, std::pair<double, double> value,
                                  const std::string& part) {
    auto bad = ok;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) bad[i] = Interval(value.first, value.second);
    }
    try {
      c->check_values(bad);
      ADD_FAILURE() << key;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_message("v1_decrease.r", {0.0, 5.0}, "[0, 5)");
  expect_message("v1_decrease.r", {6.0, 6.0}, "[0, 5)");
  expect_message("v1_decrease.d_bound_m_s2", {-1.0, -1.0}, ">= 0");
  expect_message("v1_decrease.d_bound_m_s2", {0.0, 1.0}, "fixed value");
  expect_message("position.x.k", {0.0, 1.0}, "> 0");
  EXPECT_THROW(make_v1_decrease_condition("roll"), InvalidInput);
}

}  // namespace
}  // namespace qc
