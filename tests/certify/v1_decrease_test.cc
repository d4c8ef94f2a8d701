// SPDX-License-Identifier: MIT
#include "quadcert/certify/v1_decrease.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/error.h"
#include "quadcert/loops/position_lyapunov.h"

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

TEST(V1DecreaseTest, TheSearchBoundsEncloseTheClosedFormAtEveryPointOfTheirBox) {
  // The search's form of (*), exact in q, against v1_dot_sup (the closed forms of
  // position_lyapunov.h) at random points of random boxes of (atan s, x̃2) and gains.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto range = [&](double lo, double hi, double max_width) {
    const double a = lo + u(rng) * (hi - lo), w = u(rng) * max_width;
    return Interval(a, std::min(hi, a + w));
  };
  for (int trial = 0; trial < 300; ++trial) {
    const Interval k = range(1.0, 4.0, 0.3), l = range(4.0, 10.0, 0.5);
    const Interval a = range(-1.5, 1.5, trial % 3 == 0 ? 1.0 : 0.01);
    const Interval e2 = range(-2.0, 2.0, trial % 2 == 0 ? 0.5 : 0.005);
    const double d = 0.5 * u(rng);
    const PositionAxisGainsOf<Interval> g{Interval(5.0), Interval(0.5), k, l};
    const V1DotSupBounds b = v1_dot_sup_bounds(g, a, e2, d);
    for (int i = 0; i < 20; ++i) {
      const auto at = [&](const Interval& x) { return x.lo() + u(rng) * x.width(); };
      const PositionAxisGains p{5.0, 0.5, at(k), at(l)};
      const double x2 = at(e2), s = std::tan(at(a));
      const double x1 = (s - p.l * x2) / p.k;
      const double v = v1_dot_sup(p, x1, x2, d);
      const double slack = 1e-9 * (1.0 + std::fabs(v));  // x1 -> s round trip in double
      EXPECT_LE(b.lo, v + slack) << trial;
      EXPECT_GE(b.hi, v - slack) << trial;
    }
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

/// The radius r*(g) of the far end of the set where (*) >= 0, derived independently of the
/// search. For x̃2 = ξ, (*) = max over σ = ±1 of l·(-q² + σ·D·q) + σ·D·k·ξ - k·n·|ξ|·|atan(l·ξ)|
/// with q = m·atan s + n·atan(l·ξ) (V1'_0 + d·∂V1/∂x̃2, ∂V1/∂x̃2 = l·q + k·ξ). For each σ it is
/// >= 0 exactly for q in [σ·D/2 - √Δ, σ·D/2 + √Δ], Δ = D²/4 + (σ·D·k·ξ - k·n·ξ·atan(l·ξ))/l, and
/// x̃1 = (tan((q - n·atan(l·ξ))/m) - l·ξ)/k is increasing in q, so the largest max-norm on that
/// line is at an end of the q-interval. (*) is even, so ξ >= 0 suffices; the sup over ξ is
/// taken on a grid of step 1e-5 m/s in [0, 2] (so it can only be below the true r*, by less
/// than (l/k)·1e-5 + rounding).
double analytic_radius(const PositionAxisGains& g, double d) {
  double best = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double xi = 1e-5 * i;
    const double aw = std::atan(g.l * xi);
    for (const double sigma : {1.0, -1.0}) {
      const double disc = d * d / 4.0 + (sigma * d * g.k * xi - g.k * g.n * xi * aw) / g.l;
      if (disc < 0.0) continue;
      for (const double q :
           {sigma * d / 2.0 - std::sqrt(disc), sigma * d / 2.0 + std::sqrt(disc)}) {
        const double e1 = (std::tan((q - g.n * aw) / g.m) - g.l * xi) / g.k;
        best = std::max(best, std::max(std::fabs(e1), xi));
      }
    }
  }
  return best;
}
constexpr double kGridSlack = 1e-3;  // > (l/k)·1e-5 for every gain used here

TEST(V1DecreaseTest, ThresholdsAtAPointOfGainsBracketTheAnalyticRadiusTightly) {
  const double d = 0.25, r_outer = 20.0;
  for (const PositionAxisGains& g :
       {kTable1X, PositionAxisGains{5.0, 0.5, 1.5, 10.0}, PositionAxisGains{5.0, 0.5, 3.5, 5.0},
        PositionAxisGains{4.0, 1.0, 2.0, 6.0}}) {
    const double r_star = analytic_radius(g, d);
    const PositionAxisGainsOf<Interval> gi{Interval(g.m), Interval(g.n), Interval(g.k),
                                           Interval(g.l)};
    const V1DecreaseThresholds t = v1_decrease_thresholds(gi, 0.0, r_outer * 0.99, r_outer, d);
    EXPECT_GE(t.certified_above, r_star) << g.k << " " << g.l;
    EXPECT_LE(t.falsified_to, r_star + kGridSlack) << g.k << " " << g.l;
    EXPECT_LT(t.certified_above - t.falsified_to, 5e-3) << g.k << " " << g.l;
    // A witness was found (falsified_to is -inf without one).
    EXPECT_GT(t.falsified_to, 0.0);
  }
}

TEST(V1DecreaseTest, TableOneIsDecidedFiveMillimetresEitherSideOfTheAnalyticRadius) {
  // Table 1 x with D = 0.25 m/s² (r* of the derivation above is about 0.703 m).
  const double r_star = analytic_radius(kTable1X, 0.25);
  const auto c = make_v1_decrease_condition("x");
  EXPECT_EQ(c->decide(box(kTable1X, Interval(r_star + 0.005), 20.0, 0.25)).verdict,
            Verdict::kCertified);
  EXPECT_EQ(c->decide(box(kTable1X, Interval(r_star - 0.005), 20.0, 0.25)).verdict,
            Verdict::kFalsified);
}

TEST(V1DecreaseTest, EveryLeafAgreesWithTheAnalyticRadiusAtItsCornersAndCentre) {
  // The region over (k, l, r) cut by the monotone thresholds: a certified leaf needs
  // r* < r.lo for every gain of it, a falsified one r* >= r.hi; checked at the corners and the
  // centre of each leaf's gain box against the derivation (not the search).
  const auto c = make_v1_decrease_condition("x");
  RegionOptions o;
  const double d = 0.25;
  o.parameters = {{"position.x.k", "", 2.0, 2.6},
                  {"position.x.l", "", 7.0, 8.0},
                  {"v1_decrease.r", "", 0.3, 1.2}};
  o.fixed = {{"position.x.m", 5.0},
             {"position.x.n", 0.5},
             {"v1_decrease.r_outer", 20.0},
             {"v1_decrease.d_bound_m_s2", d}};
  o.max_depth = 4;
  const RegionResult r = certify_region(*c, o);
  long certified = 0, falsified = 0;
  double total = 0.0;
  for (const auto& leaf : r.leaves) {
    total += leaf.relative_volume;
    if (leaf.decision.verdict == Verdict::kUndecided) continue;
    const bool cert = leaf.decision.verdict == Verdict::kCertified;
    (cert ? certified : falsified)++;
    if (!cert) {
      // decide_monotone's contract: the falsified part's midpoint is falsified by decide().
      ASSERT_TRUE(leaf.witness.has_value());
      EXPECT_EQ(point_verdict(*c, condition_values(*c, o, *leaf.witness)), Verdict::kFalsified);
    }
    for (const double fk : {0.0, 0.5, 1.0}) {
      for (const double fl : {0.0, 0.5, 1.0}) {
        const PositionAxisGains g{5.0, 0.5, leaf.box[0].lo() + fk * leaf.box[0].width(),
                                  leaf.box[1].lo() + fl * leaf.box[1].width()};
        const double r_star = analytic_radius(g, d);
        if (cert) {
          EXPECT_LT(r_star, leaf.box[2].lo()) << g.k << " " << g.l;
        } else {
          EXPECT_GE(r_star + kGridSlack, leaf.box[2].hi()) << g.k << " " << g.l;
        }
      }
    }
  }
  EXPECT_GT(certified, 0);
  EXPECT_GT(falsified, 0);
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(V1DecreaseTest, TheRangeOfRIsCutAtTheThresholdsNotBisected) {
  // One gain point, r in [0.3, 1.2]: one decision gives the three parts, falsified up to
  // falsified_to, undecided between, certified above certified_above; r is never bisected.
  const auto c = make_v1_decrease_condition("x");
  RegionOptions o;
  o.parameters = {{"v1_decrease.r", "", 0.3, 1.2}};
  o.fixed = {{"position.x.m", 5.0},         {"position.x.n", 0.5},
             {"position.x.k", 2.3},         {"position.x.l", 7.5},
             {"v1_decrease.r_outer", 20.0}, {"v1_decrease.d_bound_m_s2", 0.25}};
  const RegionResult r = certify_region(*c, o);
  ASSERT_EQ(r.leaves.size(), 3u);
  EXPECT_EQ(r.boxes_evaluated, 1);
  EXPECT_EQ(r.leaves[0].decision.verdict, Verdict::kFalsified);
  EXPECT_EQ(r.leaves[1].decision.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.leaves[2].decision.verdict, Verdict::kCertified);
  EXPECT_EQ(r.leaves[0].box[0].lo(), 0.3);
  EXPECT_EQ(r.leaves[0].box[0].hi(), r.leaves[1].box[0].lo());
  EXPECT_EQ(r.leaves[1].box[0].hi(), r.leaves[2].box[0].lo());
  EXPECT_EQ(r.leaves[2].box[0].hi(), 1.2);
  const double r_star = analytic_radius(kTable1X, 0.25);
  EXPECT_LE(r.leaves[1].box[0].lo(), r_star + kGridSlack);
  EXPECT_GE(r.leaves[1].box[0].hi(), r_star);
  EXPECT_LT(r.undecided_fraction, 5e-3 / 0.9);
}

TEST(V1DecreaseTest, TheReportedMarginLiesInsideTheRigorousBracket) {
  // The double margin -sup (*) of a point (reports) against the certificate's lower bound and
  // a dense sample of the annulus: lower bound <= margin <= -max over the samples.
  const auto c = make_v1_decrease_condition("x");
  const double r = 1.0, r_outer = 20.0, d = 0.25;
  const double margin = c->evaluate(std::vector<double>{5.0, 0.5, 2.3, 7.5, r, r_outer, d})[0];
  const BoxDecision dec = c->decide(box(kTable1X, Interval(r), r_outer, d));
  ASSERT_EQ(dec.verdict, Verdict::kCertified);
  EXPECT_GE(margin, dec.margins[0].lo());
  double sampled = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 400; ++i) {         // x̃2 in [0, 2]
    for (int j = -4000; j <= 4000; ++j) {  // x̃1 in [-4, 4]
      const double e2 = 0.005 * i, e1 = 0.001 * j;
      if (std::max(std::fabs(e1), e2) < r) continue;
      sampled = std::max(sampled, v1_dot_sup(kTable1X, e1, e2, d));
    }
  }
  EXPECT_LE(margin, -sampled + 1e-9);
  EXPECT_NEAR(margin, -sampled, 0.02);  // the samples are within 0.005 of every state
}

/// min V1 on the boundary of the R-square at a point of gains, derived for the test: V1 is even,
/// so the edges x̃1 = R and x̃2 = R hold it. On each, V1 = m·Φ(k·x̃1 + l·x̃2) + n·Φ(l·x̃2) +
/// ½·k·x̃2² (Φ(s) = s·atan s - ½·ln(1 + s²), convex) is convex in the free coordinate y, so
/// with y0 the root of its derivative (by bisection, clipped to [-R, R]), f(y0) is an upper
/// bound of the minimum and f(y0) + min over y in [-R, R] of f'(y0)·(y - y0) a lower bound
/// (the tangent at y0 lies below a convex f). Derivatives: on x̃1 = R, f' = m·l·atan(kR + l·y) +
/// n·l·atan(l·y) + k·y; on x̃2 = R, f' = m·k·atan(k·y + l·R).
struct Bracket {
  double lo, hi;
};
Bracket boundary_minimum_bracket(const PositionAxisGains& g, double r_outer) {
  const auto phi = [](double s) { return s * std::atan(s) - 0.5 * std::log1p(s * s); };
  const auto v1 = [&](double e1, double e2) {
    return g.m * phi(g.k * e1 + g.l * e2) + g.n * phi(g.l * e2) + 0.5 * g.k * e2 * e2;
  };
  Bracket out{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (int edge = 0; edge < 2; ++edge) {
    const auto f = [&](double y) { return edge == 0 ? v1(r_outer, y) : v1(y, r_outer); };
    const auto df = [&](double y) {
      return edge == 0 ? g.m * g.l * std::atan(g.k * r_outer + g.l * y) +
                             g.n * g.l * std::atan(g.l * y) + g.k * y
                       : g.m * g.k * std::atan(g.k * y + g.l * r_outer);
    };
    double a = -r_outer, b = r_outer;
    if (df(a) >= 0.0) {
      b = a;
    } else if (df(b) <= 0.0) {
      a = b;
    } else {
      for (int i = 0; i < 200; ++i) {
        const double c = 0.5 * (a + b);
        (df(c) < 0.0 ? a : b) = c;
      }
    }
    const double y0 = 0.5 * (a + b), s = df(y0);
    out.hi = std::min(out.hi, f(y0));
    out.lo = std::min(out.lo, f(y0) + std::min(s * (-r_outer - y0), s * (r_outer - y0)));
  }
  return out;
}

TEST(V1DecreaseTest, TheOuterLevelIsACertifiedLowerBoundWithinOnePerMilleOfTheMinimum) {
  // Table 1 x and y at R = 20 (the F14 table) and another point of gains.
  for (const PositionAxisGains& g :
       {kTable1X, PositionAxisGains{5.0, 0.5, 2.3, 7.6}, PositionAxisGains{4.0, 1.0, 3.5, 5.0}}) {
    const Bracket b = boundary_minimum_bracket(g, 20.0);
    ASSERT_LT(b.hi - b.lo, 1e-9 * b.hi);  // the derivation's bracket is tight
    const V1BoundaryMinimum m = v1_min_on_square_boundary(g.cast<Interval>(), 20.0);
    EXPECT_TRUE(m.converged);
    EXPECT_LE(m.lower, b.hi * (1.0 + 1e-12)) << g.k << " " << g.l;  // a lower bound
    EXPECT_GE(m.lower, b.lo * (1.0 - 1e-3)) << g.k << " " << g.l;   // within 1e-3
    EXPECT_GE(m.upper, b.lo * (1.0 - 1e-12)) << g.k << " " << g.l;  // a value of V1
    const V1UltimateBound u = v1_ultimate_bound(g.cast<Interval>(), 0.7, 20.0);
    EXPECT_EQ(u.level_outer, m.lower);
  }
  // Table 1 x: the minimum is in [76.2404, 76.2422] (an independent Arb computation), not at
  // the 73.34 that 256 interval pieces gave.
  const Bracket x = boundary_minimum_bracket(kTable1X, 20.0);
  EXPECT_GT(x.lo, 76.2404);
  EXPECT_LT(x.hi, 76.2422);
}

TEST(V1DecreaseTest, TheOuterLevelOverABoxOfGainsIsBelowTheMinimumAtEveryCorner) {
  // Over a box of gains (the v1-ultimate-bound leaf of the smallest certified r) the minimum
  // is over the gains too, so it is at most the derivation's minimum at each corner: the lower
  // bound must lie below each; the upper bound (a value of V1 at a gain of the box) is within
  // the tolerance of the lower one once converged, so it is at most the smallest corner
  // minimum / (1 - 1e-5), and the true minimum lies in [lower, upper], 1e-3 wide at most.
  const PositionAxisGainsOf<Interval> g{Interval(5.0), Interval(0.5), Interval(3.09375, 3.1015625),
                                        Interval(7.8125, 7.8515625)};
  const V1BoundaryMinimum m = v1_min_on_square_boundary(g, 20.0);
  double smallest = std::numeric_limits<double>::infinity();
  for (const double k : {g.k.lo(), g.k.hi()}) {
    for (const double l : {g.l.lo(), g.l.hi()}) {
      const Bracket b = boundary_minimum_bracket(PositionAxisGains{5.0, 0.5, k, l}, 20.0);
      EXPECT_LE(m.lower, b.hi * (1.0 + 1e-12));
      smallest = std::min(smallest, b.hi);
    }
  }
  EXPECT_TRUE(m.converged);
  EXPECT_LE(m.upper, smallest / (1.0 - 1e-5) * (1.0 + 1e-12));
  EXPECT_GE(m.lower, m.upper * (1.0 - 1e-3));
}

/// sup of (*) over the annulus r <= max(|x̃1|, |x̃2|) <= R at a point of gains, derived for the
/// test (grid of lines x̃2 = ξ, exact on each): with x̃2 = ξ >= 0 fixed ((*) is even),
/// q = m·atan(k·x̃1 + l·ξ) + n·atan(l·ξ) increases with x̃1, and (*) = max over σ = ±1 of
/// l·(-q² + σ·D·q) + σ·D·k·ξ - k·n·ξ·atan(l·ξ), concave in q with its vertex at σD/2: its
/// largest value over an x̃1-interval is at that vertex clipped to the interval's q-range.
double sup_on_annulus(const PositionAxisGains& g, double r, double r_outer, double d, int lines) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= lines; ++i) {
    const double xi = r_outer * i / lines, aw = std::atan(g.l * xi);
    const auto q = [&](double e1) { return g.m * std::atan(g.k * e1 + g.l * xi) + g.n * aw; };
    const auto on = [&](double e1_lo, double e1_hi) {
      for (const double sigma : {1.0, -1.0}) {
        const double qq = std::clamp(sigma * d / 2.0, q(e1_lo), q(e1_hi));
        best = std::max(
            best, g.l * (-qq * qq + sigma * d * qq) + sigma * d * g.k * xi - g.k * g.n * xi * aw);
      }
    };
    if (xi >= r) {
      on(-r_outer, r_outer);
    } else {
      on(-r_outer, -r);
      on(r, r_outer);
    }
  }
  return best;
}

TEST(V1DecreaseTest, TheCertifiedMarginMeasuresTheDistanceToVDotZeroOverThePartsAnnulus) {
  // A certified part's margin is a lower bound of -sup (*) over its own annulus (r from its
  // lower end), not of the search's boxes that reach into the set where (*) is about 0.
  const auto c = make_v1_decrease_condition("x");
  const double r_outer = 20.0, d = 0.25;
  for (const double r : {0.71, 0.8, 1.0}) {
    const BoxDecision dec = c->decide(box(kTable1X, Interval(r, 1.5), r_outer, d));
    ASSERT_EQ(dec.verdict, Verdict::kCertified) << r;
    // The lines' sup is at most the true sup (a subset of the states), so the true margin
    // -sup is at most -lines; the certified lower bound must be below it, and near it: within
    // the refinement's tolerance (1 %) and the spread of (*) over its smallest boxes (the
    // search's, divided by 16), a few per cent at these radii.
    const double lines = -sup_on_annulus(kTable1X, r, r_outer, d, 200000);
    ASSERT_GT(lines, 0.0);
    EXPECT_EQ(dec.worst_margin_lo, dec.margins[0].lo());
    EXPECT_LE(dec.worst_margin_lo, lines) << r;
    EXPECT_GE(dec.worst_margin_lo, 0.9 * lines) << r;
  }
  // The part certified by the cut at the threshold (r from just above certified_above): its
  // margin is positive and small, about the value of -(*) just outside the sliver.
  const MonotoneDecision md = c->decide_monotone(box(kTable1X, Interval(0.3, 1.2), r_outer, d));
  ASSERT_LT(md.certified_from, 1.2);
  const double at_cut = -sup_on_annulus(kTable1X, md.certified_from, r_outer, d, 200000);
  EXPECT_GT(md.certified.worst_margin_lo, 0.0);
  EXPECT_LE(md.certified.worst_margin_lo, at_cut);
}

TEST(V1DecreaseTest, TheTightestLeafOfTheUltimateBoundPresetHasItsRealMargin) {
  // The leaf that the v1-ultimate-bound report named tightest with a margin of 5.8e-11 (the
  // search's bound, reaching below its r): its margin over its own annulus, for every gain of
  // it, is at most the derivation's -sup at each corner of its gains, and well above 0.
  const auto c = make_v1_decrease_condition("x");
  const Interval k(3.09375, 3.1015625), l(7.8125, 7.8515625);
  const Interval r(0.4755839972398408, 0.47685555607120145);
  const BoxDecision dec = c->decide({5.0, 0.5, k, l, r, 20.0, 0.25});
  ASSERT_EQ(dec.verdict, Verdict::kCertified);
  double smallest = std::numeric_limits<double>::infinity();
  for (const double kk : {k.lo(), k.hi()}) {
    for (const double ll : {l.lo(), l.hi()}) {
      smallest = std::min(smallest, -sup_on_annulus(PositionAxisGains{5.0, 0.5, kk, ll}, r.lo(),
                                                    20.0, 0.25, 20000));
    }
  }
  EXPECT_LE(dec.worst_margin_lo, smallest);
  EXPECT_GT(dec.worst_margin_lo, 1e-4);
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
