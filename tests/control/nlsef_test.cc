// SPDX-License-Identifier: MIT
#include "quadcert/control/nlsef.h"

#include <gtest/gtest.h>

namespace qc {
namespace {

TEST(NlsefTest, MatchesEquation20) {
  // u = (α1 fal(v - z1) - z2)/b0; ζ = 0.25 > δ2: fal = 0.5.
  const NlsefGains g{};
  EXPECT_NEAR(nlsef(g, 500.0, 1.0, 0.75, 2.0), (15.0 * 0.5 - 2.0) / 500.0, 1e-15);
}

TEST(NlsefTest, CompensatesTheEstimatedDisturbanceExactly) {
  // ζ = 0: b0 u = -z2, which cancels f when z2 = f in (14).
  EXPECT_NEAR(500.0 * nlsef(NlsefGains{}, 500.0, 0.3, 0.3, 7.0), -7.0, 1e-12);
}

TEST(NlsefTest, InvalidGainsAreRejected) {
  NlsefGains g{};
  g.sigma1 = 1.5;
  EXPECT_THROW(g.validate("attitude.roll"), std::invalid_argument);
}

}  // namespace
}  // namespace qc
