// SPDX-License-Identifier: MIT
#include "quadcert/control/rate_step_response.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

// GIVEN a proportional rate controller M = K·(v - ω) on I·ω' = M, sampled with ZOH,
// THEN ω[k] = v·(1 - (1 - T·K/I)^k): the 10 % and 90 % crossings are the first k with
// (1 - a)^k <= 0.9 resp. 0.1, a = T·K/I, so the rise time is known in closed form.
TEST(RateStepResponseTest, ProportionalLoopMatchesDiscreteClosedForm) {
  RateStepOptions o;
  const double K = 0.05;  // a = 1e-3 * 0.05 / 2e-3 = 0.025
  const auto r = rate_step_response([K](double v, double w) { return K * (v - w); }, o);
  const double a = o.sample_period_s * K / o.inertia_kg_m2;
  const double k_low = std::ceil(std::log(0.9) / std::log(1.0 - a));
  const double k_high = std::ceil(std::log(0.1) / std::log(1.0 - a));
  EXPECT_NEAR(r.rise_time_s, (k_high - k_low) * o.sample_period_s, 1e-12);
  EXPECT_DOUBLE_EQ(r.overshoot_fraction, 0.0);
  EXPECT_NEAR(r.final_rate_rad_s, 1.0, 1e-9);
}

TEST(RateStepResponseTest, NeverReachingTheStepGivesNaNRiseTime) {
  const auto r = rate_step_response([](double, double) { return 0.0; }, RateStepOptions{});
  EXPECT_TRUE(std::isnan(r.rise_time_s));
}

TEST(RateStepResponseTest, RejectsNonPositiveInertia) {
  RateStepOptions o;
  o.inertia_kg_m2 = 0.0;
  EXPECT_THROW(rate_step_response([](double, double) { return 0.0; }, o), std::invalid_argument);
}

}  // namespace
}  // namespace qc
