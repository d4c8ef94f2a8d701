// SPDX-License-Identifier: MIT
#include "quadcert/certify/theorem2_23.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/certify/conditions.h"
#include "quadcert/certify/region.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(Theorem223Test, RegionIsAboveTheLineAlpha1EqualsM1OverFalZeta0) {
  // σ1 = 0.5, δ2 = 0.01, ζ0 = 0.1 > δ2: fal(ζ0) = sqrt(0.1); (23) holds iff α1 >= M1/sqrt(0.1).
  const auto c = make_condition("theorem2-23", {});
  RegionOptions o;
  o.parameters = {{"attitude.roll.alpha1", "", 0.5, 60.0}, {"theorem2_23.m1", "", 0.0, 20.0}};
  o.fixed = {{"attitude.roll.sigma1", 0.5},
             {"attitude.roll.delta2", 0.01},
             {"theorem2_23.zeta0_rad_s", 0.1}};
  o.max_depth = 20;
  o.min_relative_width = 1.0 / 64.0;
  const RegionResult r = certify_region(*c, o);
  const double slope = 1.0 / std::sqrt(0.1);  // α1 = slope·M1 on the boundary
  for (const auto& leaf : r.leaves) {
    if (leaf.decision.verdict == Verdict::kCertified) {
      EXPECT_GE(leaf.box[0].lo(), slope * leaf.box[1].hi() * (1 - 1e-12));
    } else if (leaf.decision.verdict == Verdict::kFalsified) {
      EXPECT_LT(leaf.box[0].hi(), slope * leaf.box[1].lo());
    }
  }
  // Exact certified area: α1 >= slope·M1 within the box, as a fraction.
  // ∫_0^20 (60 - max(0.5, slope·M1))+ dM1 over 59.5·20.
  double area = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double m1 = 20.0 * (i + 0.5) / n;
    area += std::max(0.0, 60.0 - std::max(0.5, slope * m1)) * 20.0 / n;
  }
  const double exact = area / (59.5 * 20.0);
  EXPECT_LE(r.certified_fraction, exact + 1e-6);
  EXPECT_GE(r.certified_fraction + r.undecided_fraction, exact - 1e-6);
}

TEST(Theorem223Test, SigmaAndDeltaMustBeFixedValuesNamedByTheirKey) {
  const auto c = make_theorem2_23_condition("pitch");
  const std::vector<Interval> v = {Interval(30.0), Interval(0.4, 0.6), Interval(0.01),
                                   Interval(5.0), Interval(0.1)};
  try {
    (void)c->evaluate(v);
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("attitude.pitch.sigma1"), std::string::npos) << e.what();
  }
  const auto in = c->inputs();
  EXPECT_EQ(in[3].key, kTheorem223M1Key);
  EXPECT_EQ(in[3].source, InputSource::kCondition);
  EXPECT_EQ(theorem2_23_defaults().at(kTheorem223Zeta0Key), 0.1);
}

}  // namespace
}  // namespace qc
