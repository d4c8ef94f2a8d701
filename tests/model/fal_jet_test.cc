// SPDX-License-Identifier: MIT
#include "quadcert/model/fal_jet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/error.h"

namespace qc {
namespace {

/// fal'(e) from the Notations' definition: δ^(α-1) on |e| < δ, α|e|^(α-1) on |e| > δ.
double slope(double e, double alpha, double delta) {
  return std::fabs(e) < delta ? std::pow(delta, alpha - 1.0)
                              : alpha * std::pow(std::fabs(e), alpha - 1.0);
}

// GIVEN intervals inside one branch, straddling a breakpoint, or around 0, THEN the slope
// range contains fal' at every sampled point, and the jet's derivative is that range times
// the seed.
TEST(FalJetTest, SlopeRangeContainsTheSlopeAtEveryPoint) {
  const double delta = 0.01;
  std::mt19937_64 rng(3);
  for (double alpha : {0.5, 0.25, 0.75}) {
    for (const Interval& e : {Interval(-0.004, 0.003), Interval(0.005, 0.02), Interval(-0.3, -0.02),
                              Interval(-0.05, 0.5), Interval(0.2, 0.21)}) {
      const Interval s = fal_slope_range(e, alpha, Interval(delta));
      std::uniform_real_distribution<double> u(e.lo(), e.hi());
      for (int i = 0; i < 500; ++i) {
        const double x = u(rng);
        EXPECT_TRUE(s.contains(slope(x, alpha, delta))) << alpha << " " << x;
      }
      const IntervalJet<1> r = fal(IntervalJet<1>::variable(e, 0), alpha, delta);
      EXPECT_EQ(r.derivative(0), s * Interval(1.0));
      EXPECT_EQ(r.value(), fal(e, alpha, Interval(delta)));
    }
  }
}

// In the linear branch the slope is the point δ^(α-1) (enclosed), whatever the interval's
// width; beyond it the range narrows with the interval ([α M^(α-1), α m^(α-1)]).
TEST(FalJetTest, SlopeRangeIsTightWithinOneBranch) {
  const Interval lin = fal_slope_range(Interval(-0.009, 0.009), 0.5, Interval(0.01));
  EXPECT_TRUE(lin.contains(10.0));
  EXPECT_LT(lin.width(), 1e-13);
  const Interval out = fal_slope_range(Interval(0.04, 0.09), 0.5, Interval(0.01));
  EXPECT_NEAR(out.lo(), 0.5 / 0.3, 1e-12);
  EXPECT_NEAR(out.hi(), 0.5 / 0.2, 1e-12);
  EXPECT_EQ(fal_slope_range(Interval(-3.0, 5.0), 1.0, Interval(0.01)), Interval(1.0));
}

// δ = 0 with e reaching 0: fal is not Lipschitz there, the slope range is unbounded; a
// breakpoint carrying a derivative is refused.
TEST(FalJetTest, UnboundedSlopeAndDifferentiatedBreakpoint) {
  EXPECT_EQ(fal_slope_range(Interval(-0.1, 0.1), 0.5, Interval(0.0)).hi(),
            std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)fal(IntervalJet<1>::variable(Interval(0.1), 0), 0.5,
                         IntervalJet<1>::variable(Interval(0.01), 0)),
               InvalidInput);
}

}  // namespace
}  // namespace qc
