// SPDX-License-Identifier: MIT
#include "quadcert/certify/eso_conditions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

/// The Jury conditions in closed form for A = [[1 - Tβ1, T], [-Tβ2δ^(α-1), 1]]
/// (a = Tβ1, b = T²β2δ^(α-1)): det = 1 - a + b, tr = 2 - a, stable iff b > 0, b < a and
/// 2a - b < 4. Returns the smallest of the three slacks (> 0: stable).
double analytic_jury_slack(double t, double beta1, double beta2, double alpha, double delta) {
  const double a = t * beta1;
  const double b = t * t * beta2 * std::pow(delta, alpha - 1.0);
  return std::min({b, a - b, 4.0 - 2.0 * a + b});
}

RegionOptions roll_plane(double t, double delta) {
  RegionOptions o;
  o.parameters = {{"attitude.roll.beta1", "1/s", 1.0, 4000.0},
                  {"attitude.roll.beta2", "", 0.0, 4.0e5}};
  o.fixed = {{"scenario.sample_period_s", t},
             {"attitude.roll.eso_alpha", 0.5},
             {"attitude.roll.delta1", delta}};
  o.max_depth = 20;
  o.min_relative_width = 1.0 / 128.0;
  return o;
}

TEST(EsoLinearDiscreteTest, CertifiedBoxesLieInTheAnalyticStableSetAndFalsifiedOnesOutside) {
  const auto c = make_condition("eso-linear-discrete", {});
  for (const double t : {1e-3, 2e-3}) {
    const RegionOptions o = roll_plane(t, 0.01);
    const RegionResult r = certify_region(*c, o);
    long certified = 0, falsified = 0;
    for (const auto& leaf : r.leaves) {
      // The stable set is convex in (β1, β2) (three half-planes): a box is inside iff its
      // corners are.
      for (const double b1 : {leaf.box[0].lo(), leaf.box[0].hi()}) {
        for (const double b2 : {leaf.box[1].lo(), leaf.box[1].hi()}) {
          const double slack = analytic_jury_slack(t, b1, b2, 0.5, 0.01);
          if (leaf.decision.verdict == Verdict::kCertified) {
            EXPECT_GT(slack, 0.0);
          }
          if (leaf.decision.verdict == Verdict::kFalsified) {
            EXPECT_LE(slack, 1e-12);
          }
        }
      }
      certified += leaf.decision.verdict == Verdict::kCertified;
      falsified += leaf.decision.verdict == Verdict::kFalsified;
    }
    EXPECT_GT(certified, 0);
    EXPECT_GT(falsified, 0);
    EXPECT_LT(r.undecided_fraction, 0.05);
  }
}

TEST(EsoLinearDiscreteTest, MarginsAtAPointMatchTheClosedForm) {
  const auto c = make_condition("eso-linear-discrete", {});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> b1(1.0, 4000.0), b2(0.0, 4e5), dl(1e-4, 0.05);
  for (int i = 0; i < 200; ++i) {
    const double t = 1e-3, beta1 = b1(rng), beta2 = b2(rng), delta = dl(rng);
    const std::vector<double> v = {t, beta1, beta2, 0.5, delta};
    const auto m = c->evaluate(v);
    const double a = t * beta1, b = t * t * beta2 / std::sqrt(delta);
    const double det = 1.0 - a + b;
    EXPECT_NEAR(m[0], 1.0 - det, 1e-9);
    EXPECT_NEAR(m[1], 1.0 + det, 1e-9);
    EXPECT_NEAR(m[2], b, 1e-9);                  // p(1) = 1 - tr + det
    EXPECT_NEAR(m[3], 4.0 - 2.0 * a + b, 1e-9);  // p(-1) = 1 + tr + det
    // The interval evaluation at the point encloses the double one.
    const std::vector<Interval> vi(v.begin(), v.end());
    const auto mi = c->evaluate(vi);
    for (std::size_t k = 0; k < m.size(); ++k) EXPECT_TRUE(mi[k].contains(m[k]));
  }
}

TEST(EsoLinearDiscreteTest, TableTwoRollIsStableAtOneMillisecondAndUnstableAtTwo) {
  // a = Tβ1, b = T²·β2/sqrt(δ1): T = 1 ms: 2a - b = 2.8 - 0.29 < 4; T = 2 ms: 5.6 - 1.16 > 4.
  const auto c = make_condition("eso-linear-discrete", {});
  EXPECT_EQ(point_verdict(*c, {1e-3, 1.4e3, 2.9e4, 0.5, 0.01}), Verdict::kCertified);
  EXPECT_EQ(point_verdict(*c, {2e-3, 1.4e3, 2.9e4, 0.5, 0.01}), Verdict::kFalsified);
}

TEST(EsoConditionTest, MarginIsBeta2MinusThreeQuartersBeta1Squared) {
  const auto c = make_condition("eso-condition", {});
  EXPECT_DOUBLE_EQ(c->evaluate(std::vector<double>{100.0, 8000.0})[0], 500.0);
  // On the boundary the strict inequality fails, and the exact interval product shows it.
  EXPECT_EQ(point_verdict(*c, {100.0, 7500.0}), Verdict::kFalsified);
  EXPECT_EQ(point_verdict(*c, {100.0, 7501.0}), Verdict::kCertified);
}

RegionOptions roa_box(double t) {
  RegionOptions o;
  o.parameters = {{"eso_discrete_roa.e1_rad_s", "", -2.0, 2.0},
                  {"eso_discrete_roa.e2_rad_s2", "", -2000.0, 2000.0}};
  o.fixed = {{"scenario.sample_period_s", t},
             {"attitude.roll.beta1", 1.4e3},
             {"attitude.roll.beta2", 2.9e4},
             {"attitude.roll.eso_alpha", 0.5},
             {"attitude.roll.delta1", 0.01}};
  o.max_depth = 40;
  o.min_relative_width = 1.0 / 65536.0;
  return o;
}

TEST(EsoDiscreteRoaTest, CertifiedLeavesDecreaseVAtSampledPointsAndTheLevelSetIsInsideTheBox) {
  const auto c = make_condition("eso-discrete-roa", {});
  const RegionOptions o = roa_box(1e-3);
  const RegionResult r = certify_region(*c, o);
  ASSERT_EQ(r.summary.at("linear_part_schur_stable"), 1.0);
  const double level = r.summary.at("certified_level");
  EXPECT_GT(level, 0.0);
  // {V < c} inside the box: its extents are below the box's half-widths.
  EXPECT_LE(r.summary.at("certified_max_abs_e1_rad_s"), 2.0);
  EXPECT_LE(r.summary.at("certified_max_abs_e2_rad_s2"), 2000.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p00 = r.summary.at("P00"), p01 = r.summary.at("P01"), p11 = r.summary.at("P11");
  const auto v = [&](double e1, double e2) {
    return p00 * e1 * e1 + 2 * p01 * e1 * e2 + p11 * e2 * e2;
  };
  // The error map at a point, written out from (18)-(19) by hand for the test (fal, α = 1/2).
  const auto step = [](double e1, double e2) {
    const double t = 1e-3, d = 0.01;
    const double f =
        std::abs(e1) <= d ? e1 / std::sqrt(d) : std::copysign(std::sqrt(std::abs(e1)), e1);
    return std::pair<double, double>{e1 + t * (e2 - 1.4e3 * e1), e2 - t * 2.9e4 * f};
  };
  int checked = 0;
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict != Verdict::kCertified) continue;
    for (int k = 0; k < 3; ++k) {
      const double e1 = leaf.box[0].lo() + u(rng) * leaf.box[0].width();
      const double e2 = leaf.box[1].lo() + u(rng) * leaf.box[1].width();
      if (e1 == 0.0 && e2 == 0.0) continue;
      const auto [n1, n2] = step(e1, e2);
      EXPECT_LT(v(n1, n2), v(e1, e2) * (1 + 1e-12)) << e1 << ", " << e2;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(EsoDiscreteRoaTest, AtTwoMillisecondsTheLinearPartIsUnstableAndNothingIsCertified) {
  const auto c = make_condition("eso-discrete-roa", {});
  RegionOptions o = roa_box(2e-3);
  o.min_relative_width = 1.0 / 8.0;
  const RegionResult r = certify_region(*c, o);
  EXPECT_EQ(r.summary.at("linear_part_schur_stable"), 0.0);
  EXPECT_EQ(r.certified_fraction, 0.0);
}

/// The linear part at T = 2 ms, Table 2 roll (δ1 = 0.01, α = 1/2), by hand: a = Tβ1 = 2.8,
/// b = T²β2·δ1^(-1/2) = 4e-6·2.9e4·10 = 1.16; A = [[1 - a, T], [-Tβ2·10, 1]], so
/// tr = 2 - a = -0.8, det = 1 - a + b = -0.64, p(-1) = 1 + tr + det = 4 - 2a + b = -0.44 < 0,
/// and the eigenvalues (tr ± sqrt(tr² - 4 det))/2 = (-0.8 ± sqrt(3.2))/2: 0.4944 and
/// λ = -1.29443 (|λ| > 1). The other margins: 1 - det = 1.64, 1 + det = 0.36, p(1) = b = 1.16.
TEST(EsoDiscreteRoaTest, AtTwoMillisecondsEveryBoxIsFalsifiedByTheUnstableEigenvalue) {
  const auto c = make_condition("eso-discrete-roa", {});
  const RegionOptions o = roa_box(2e-3);
  const RegionResult r = certify_region(*c, o);
  // The reason does not depend on the errors: the root box is falsified, not split.
  EXPECT_EQ(r.falsified_fraction, 1.0);
  ASSERT_EQ(r.leaves.size(), 1u);
  const RegionLeaf& leaf = r.leaves[0];
  ASSERT_EQ(leaf.decision.verdict, Verdict::kFalsified);
  // The reason: the margins are minus_delta_v (no V: unknown) and the Jury margins of A.
  const auto specs = c->margin_specs();
  ASSERT_EQ(specs.size(), 5u);
  EXPECT_EQ(specs[4].name, "p_at_minus_1_linear_part");
  ASSERT_EQ(leaf.decision.margins.size(), 5u);
  EXPECT_FALSE(std::isfinite(leaf.decision.margins[0].lo()));
  EXPECT_LT(leaf.decision.margins[4].hi(), 0.0);
  EXPECT_NEAR(leaf.decision.margins[4].mid(), -0.44, 1e-12);
  EXPECT_NEAR(leaf.decision.margins[1].mid(), 1.64, 1e-12);
  EXPECT_NEAR(leaf.decision.margins[2].mid(), 0.36, 1e-12);
  EXPECT_NEAR(leaf.decision.margins[3].mid(), 1.16, 1e-12);
  // The witness point (the box's midpoint, e = 0) is falsified too.
  ASSERT_TRUE(leaf.witness.has_value());
  EXPECT_EQ(point_verdict(*c, {2e-3, 1.4e3, 2.9e4, 0.5, 0.01, 0.0, 0.0}), Verdict::kFalsified);
  // The summary: the eigenvalue and a validated trajectory that leaves the box.
  EXPECT_EQ(r.summary.at("linear_part_unstable"), 1.0);
  const double lambda = (-0.8 - std::sqrt(3.2)) / 2.0;
  EXPECT_NEAR(r.summary.at("unstable_eigenvalue"), lambda, 1e-12);
  EXPECT_EQ(r.summary.at("witness_validated"), 1.0);
  // The start: δ1·2^-20 along the eigenvector (1, (λ - 1 + a)/T), scaled so that the larger
  // entry has that size; e2/e1 = (λ - 1 + 2.8)/0.002 = 252.78.
  const double e10 = r.summary.at("witness_e1_0"), e20 = r.summary.at("witness_e2_0");
  EXPECT_NEAR(e20 / e10, (lambda + 1.8) / 2e-3, 1e-6);
  EXPECT_NEAR(std::abs(e20), 0.01 / 1048576.0, 1e-18);
  // The exit enclosure (MPFI) lies outside the box |e1| <= 2, |e2| <= 2000.
  const double lo1 = r.summary.at("witness_exit_e1_lo"), hi1 = r.summary.at("witness_exit_e1_hi");
  const double lo2 = r.summary.at("witness_exit_e2_lo"), hi2 = r.summary.at("witness_exit_e2_hi");
  EXPECT_TRUE(lo1 > 2.0 || hi1 < -2.0 || lo2 > 2000.0 || hi2 < -2000.0);
  // In the strip |e1| <= δ1 the map is A and x0 is on the eigenvector of λ, so e1 after k
  // steps is λ^k·e1_0 there: the trajectory leaves the strip (and only then the box) after at
  // least log(0.01 / |e1_0|) / log|λ| steps (about 75).
  const double steps = r.summary.at("witness_steps");
  EXPECT_GE(steps, std::floor(std::log(0.01 / std::abs(e10)) / std::log(-lambda)));
  EXPECT_LT(steps, 1000.0);
  // An independent replay of those steps in double from (18)-(19) written out by hand.
  double e1 = e10, e2 = e20;
  for (int k = 0; k < int(steps); ++k) {
    const double f =
        std::abs(e1) <= 0.01 ? e1 / std::sqrt(0.01) : std::copysign(std::sqrt(std::abs(e1)), e1);
    const double n1 = e1 + 2e-3 * (e2 - 1.4e3 * e1);
    e2 = e2 - 2e-3 * 2.9e4 * f;
    e1 = n1;
  }
  EXPECT_NEAR(e1, r.summary.at("witness_exit_e1_rad_s"), 1e-6 * std::abs(e1));
  EXPECT_TRUE(std::abs(e1) > 2.0 || std::abs(e2) > 2000.0);
  // No sublevel set is claimed.
  EXPECT_EQ(r.summary.count("certified_level"), 0u);
}

TEST(EsoDiscreteRoaTest, AtOneMillisecondTableTwoIsNotFalsified) {
  // a = 1.4, b = 0.29 (F11): every Jury margin > 0, so no box is falsified by the linear part.
  const auto c = make_condition("eso-discrete-roa", {});
  RegionOptions o = roa_box(1e-3);
  o.min_relative_width = 1.0 / 64.0;
  const RegionResult r = certify_region(*c, o);
  EXPECT_EQ(r.falsified_fraction, 0.0);
  EXPECT_EQ(r.summary.at("linear_part_unstable"), 0.0);
  EXPECT_EQ(point_verdict(*c, {1e-3, 1.4e3, 2.9e4, 0.5, 0.01, 0.0, 0.0}), Verdict::kCertified);
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict != Verdict::kCertified) continue;
    for (std::size_t k = 1; k < 5; ++k) EXPECT_GT(leaf.decision.margins[k].lo(), 0.0);
  }
}

TEST(EsoDiscreteRoaTest, OnTheStabilityBoundaryNothingIsFalsifiedOrCertified) {
  // Gains exactly on 2a - b = 4 (p(-1) = 0, an eigenvalue -1): δ1 = 1/4, α = 1/2 so
  // δ1^(α-1) = 2; T = 2^-9, β1 = 1280: a = 2.5; β2 = 2^17: b = T²·β2·2 = 1; 4 - 2a + b = 0.
  // The enclosure of p(-1) straddles 0, so neither verdict is proved; just inside (β2 larger,
  // b > 2a - 4) and just outside (β2 smaller) the verdicts are certified and falsified.
  const auto c = make_condition("eso-discrete-roa", {});
  const double t = 1.0 / 512.0;
  EXPECT_EQ(point_verdict(*c, {t, 1280.0, 131072.0, 0.5, 0.25, 0.0, 0.0}), Verdict::kUndecided);
  EXPECT_EQ(point_verdict(*c, {t, 1280.0, 131072.0, 0.5, 0.25, 1.0, 1.0}), Verdict::kUndecided);
  EXPECT_EQ(point_verdict(*c, {t, 1280.0, 131072.0 * 0.99, 0.5, 0.25, 1.0, 1.0}),
            Verdict::kFalsified);
  EXPECT_EQ(point_verdict(*c, {t, 1280.0, 131072.0 * 1.01, 0.5, 0.25, 0.0, 0.0}),
            Verdict::kCertified);
  RegionOptions o = roa_box(t);
  o.fixed = {{"scenario.sample_period_s", t},
             {"attitude.roll.beta1", 1280.0},
             {"attitude.roll.beta2", 131072.0},
             {"attitude.roll.eso_alpha", 0.5},
             {"attitude.roll.delta1", 0.25}};
  o.max_depth = 6;
  const RegionResult r = certify_region(*c, o);
  EXPECT_EQ(r.undecided_fraction, 1.0);
  EXPECT_EQ(r.summary.at("linear_part_unstable"), 0.0);
}

TEST(EsoConditionsTest, EachAxisReadsItsOwnNamedGains) {
  // Two axes: the inputs are T, then β1, β2, α, δ1 of each axis, and each axis's margins come
  // from its own gains (the pitch gains here are Table 2's at 2 ms: unstable).
  ConditionSettings s;
  s.attitude_axes = {"roll", "pitch"};
  const auto c = make_eso_linear_discrete_condition(s.attitude_axes);
  const auto in = c->inputs();
  ASSERT_EQ(in.size(), 9u);
  EXPECT_EQ(in[0].key, "scenario.sample_period_s");
  EXPECT_EQ(in[5].key, "attitude.pitch.beta1");
  EXPECT_EQ(in[8].key, "attitude.pitch.delta1");
  for (const auto& i : in) EXPECT_EQ(i.source, InputSource::kScenario) << i.key;
  const std::vector<double> v = {1e-3, 1.4e3, 2.9e4, 0.5, 0.01, 2.8e3, 2.9e4, 0.5, 0.01};
  const auto m = c->evaluate(v);
  ASSERT_EQ(m.size(), 8u);
  const auto roll =
      c->evaluate(std::vector<double>{1e-3, 1.4e3, 2.9e4, 0.5, 0.01, 1.4e3, 2.9e4, 0.5, 0.01});
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(m[k], roll[k]);  // roll: the same gains
  EXPECT_LT(m[7], 0.0);  // pitch: p(-1) = 4 - 2·2.8 + 0.29 < 0
  const auto betas = make_eso_condition_condition({"yaw"})->inputs();
  ASSERT_EQ(betas.size(), 2u);
  EXPECT_EQ(betas[1].key, "attitude.yaw.beta2");
}

TEST(EsoConditionsTest, TheRoaBoxDimensionsAreTheConditionsOwnKeys) {
  const auto in = make_eso_discrete_roa_condition("roll")->inputs();
  ASSERT_EQ(in.size(), 7u);
  EXPECT_EQ(in[5].key, kEsoDiscreteRoaE1Key);
  EXPECT_EQ(in[5].source, InputSource::kCondition);
  EXPECT_EQ(in[6].key, kEsoDiscreteRoaE2Key);
  EXPECT_EQ(eso_discrete_roa_defaults().count(kEsoDiscreteRoaE2Key), 1u);
}

}  // namespace
}  // namespace qc
