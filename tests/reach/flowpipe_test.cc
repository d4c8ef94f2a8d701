// SPDX-License-Identifier: MIT
#include "quadcert/reach/flowpipe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/error.h"

namespace qc {
namespace {

/// x' = y, y' = -x: the flow is the rotation by -t.
struct Oscillator {
  template <class S>
  std::array<S, 2> operator()(const std::array<S, 2>& x) const {
    return {x[1], -x[0]};
  }
};

/// x' = -x³: x(t) = x0 / sqrt(1 + 2 x0² t), increasing in x0.
struct CubicDecay {
  template <class S>
  std::array<S, 1> operator()(const std::array<S, 1>& x) const {
    return {-(x[0] * x[0] * x[0])};
  }
};
double cubic_exact(double x0, double t) { return x0 / std::sqrt(1.0 + 2.0 * x0 * x0 * t); }

/// x' = x²: x(t) = x0 / (1 - x0 t), which escapes at t = 1/x0.
struct Riccati {
  template <class S>
  std::array<S, 1> operator()(const std::array<S, 1>& x) const {
    return {x[0] * x[0]};
  }
};

// A linear flow maps a zonotope exactly: from the box [0.9, 1.1] × [-0.1, 0.1] the hull at t
// is the rotated box's, |cos t|·a + |sin t|·b around the rotated centre, up to the Taylor
// remainders; and every exact image of a point of the box lies in it.
TEST(FlowpipeTest, HarmonicOscillatorFromABoxIsTheExactRotation) {
  FlowpipeOptions o;
  o.step_s = 0.05;
  o.horizon_s = 3.0;
  const Zonotope<2> z0 = Zonotope<2>::of_box({Interval(0.9, 1.1), Interval(-0.1, 0.1)});
  const Flowpipe<2> fp = compute_flowpipe<2, 6>(Oscillator{}, z0, o);
  ASSERT_TRUE(fp.complete) << fp.stopped_because;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(0.9, 1.1), uy(-0.1, 0.1);
  for (const auto& s : fp.steps) {
    const double t = s.t1, c = std::cos(t), sn = std::sin(t);
    for (int q = 0; q < 50; ++q) {
      const double x = q < 4 ? ((q & 1) ? 1.1 : 0.9) : ux(rng);
      const double y = q < 4 ? ((q & 2) ? 0.1 : -0.1) : uy(rng);
      EXPECT_TRUE(s.at_end[0].contains(c * x + sn * y)) << t;
      EXPECT_TRUE(s.at_end[1].contains(-sn * x + c * y)) << t;
    }
    const double hx = std::fabs(c) * 0.1 + std::fabs(sn) * 0.1;
    EXPECT_NEAR(s.at_end[0].rad(), hx, 1e-9) << t;
    EXPECT_NEAR(s.at_end[0].mid(), c * 1.0, 1e-9) << t;
  }
}

// x' = -x³ from [0.5, 1]: the enclosure at every step's end contains the exact set
// [x(t; 0.5), x(t; 1)], and over each step the solutions at its two ends.
TEST(FlowpipeTest, CubicDecayContainsTheClosedFormSolutionSet) {
  FlowpipeOptions o;
  o.step_s = 0.01;
  o.horizon_s = 2.0;
  const Flowpipe<1> fp =
      compute_flowpipe<1, 4>(CubicDecay{}, Zonotope<1>::of_box({Interval(0.5, 1.0)}), o);
  ASSERT_TRUE(fp.complete) << fp.stopped_because;
  for (const auto& s : fp.steps) {
    const double lo = cubic_exact(0.5, s.t1), hi = cubic_exact(1.0, s.t1);
    EXPECT_LE(s.at_end[0].lo(), lo) << s.t1;
    EXPECT_GE(s.at_end[0].hi(), hi) << s.t1;
    EXPECT_LE(s.over_step[0].lo(), lo);
    EXPECT_GE(s.over_step[0].hi(), cubic_exact(1.0, s.t0));
  }
}

// The mean-value form's overestimate comes from the Jacobian's variation over the set: second
// order in the set's width. From [1 - w, 1], halving w divides the excess width at t = 2 over
// the exact set by about 4.
TEST(FlowpipeTest, OverestimateIsSecondOrderInTheInitialWidth) {
  const auto excess = [](double w) {
    FlowpipeOptions o;
    o.step_s = 0.01;
    o.horizon_s = 2.0;
    const Flowpipe<1> fp =
        compute_flowpipe<1, 4>(CubicDecay{}, Zonotope<1>::of_box({Interval(1.0 - w, 1.0)}), o);
    EXPECT_TRUE(fp.complete);
    const double exact = cubic_exact(1.0, 2.0) - cubic_exact(1.0 - w, 2.0);
    return fp.steps.back().at_end[0].width() - exact;
  };
  const double e1 = excess(0.1), e2 = excess(0.05);
  EXPECT_GT(e2, 0.0);
  EXPECT_GT(e1 / e2, 3.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 6.0) << e1 << " " << e2;
}

// With a coarse step and a low order from a point, the Taylor remainder is what makes the
// enclosure contain the solution: the truncated series alone misses it by far more than the
// rounding (a mutation that drops the remainder fails here).
TEST(FlowpipeTest, CoarseStepFromAPointStillContainsTheSolution) {
  FlowpipeOptions o;
  o.step_s = 0.25;
  o.horizon_s = 2.0;
  const Flowpipe<1> fp =
      compute_flowpipe<1, 1>(CubicDecay{}, Zonotope<1>::of_box({Interval(1.0)}), o);
  ASSERT_TRUE(fp.complete) << fp.stopped_because;
  double x = 1.0;  // the truncated series (Euler) alone
  for (const auto& s : fp.steps) {
    const double exact = cubic_exact(1.0, s.t1);
    EXPECT_TRUE(s.at_end[0].contains(exact))
        << s.t1 << " " << s.at_end[0].lo() << " " << s.at_end[0].hi() << " " << exact;
    x = x - 0.25 * x * x * x;
  }
  EXPECT_GT(std::fabs(x - cubic_exact(1.0, 2.0)), 1e-3);  // the remainder is not negligible
  EXPECT_GT(fp.steps.back().at_end[0].width(), 1e-3);
}

// From a point the enclosure's width is the accumulated remainder, O(h^P) over a fixed
// horizon: halving h divides it by about 2^P (order 4: at least 2^3 here).
TEST(FlowpipeTest, WidthFromAPointConvergesWithTheOrderOfTheMethod) {
  const auto width = [](double h) {
    FlowpipeOptions o;
    o.step_s = h;
    o.horizon_s = 1.0;
    const Flowpipe<1> fp =
        compute_flowpipe<1, 4>(CubicDecay{}, Zonotope<1>::of_box({Interval(1.0)}), o);
    EXPECT_TRUE(fp.complete);
    EXPECT_TRUE(fp.steps.back().at_end[0].contains(cubic_exact(1.0, 1.0)));
    return fp.steps.back().at_end[0].width();
  };
  const double w1 = width(0.2), w2 = width(0.1);
  EXPECT_GT(w1 / w2, 8.0) << w1 << " " << w2;
  EXPECT_LT(w1 / w2, 64.0) << w1 << " " << w2;
}

// A system that blows up (x' = x², x0 = 1: x = 1/(1 - t)) stops with a reason before t = 1,
// never with a bounded enclosure past the blow-up.
TEST(FlowpipeTest, FiniteEscapeStopsTheFlowpipe) {
  FlowpipeOptions o;
  o.step_s = 0.01;
  o.horizon_s = 2.0;
  const Flowpipe<1> fp = compute_flowpipe<1, 4>(Riccati{}, Zonotope<1>::of_box({Interval(1.0)}), o);
  EXPECT_FALSE(fp.complete);
  EXPECT_FALSE(fp.stopped_because.empty());
  ASSERT_FALSE(fp.steps.empty());
  EXPECT_LT(fp.steps.back().t1, 1.0);
  for (const auto& s : fp.steps) EXPECT_TRUE(s.at_end[0].contains(1.0 / (1.0 - s.t1)));
}

/// x' = -x: with an input |w| <= ε the reachable set from [a, b] at t is
/// [a·e^-t - ε(1 - e^-t), b·e^-t + ε(1 - e^-t)] (the extremes are w = ∓ε held).
struct LinearDecay {
  template <class S>
  std::array<S, 1> operator()(const std::array<S, 1>& x) const {
    return {-x[0]};
  }
};

// The differential inclusion x' = -x + w, |w| <= ε: flowpipe_step's enclosure contains the exact
// reachable set at every step and is within 1 % of its width (the Gronwall bound of the input
// uses C = max(0, -1) = 0, so each step adds h·ε plus an O(h²) tail, against the exact
// ε·(1 - e^-h)). Without the input bound the exact set is not contained.
TEST(FlowpipeTest, InputBoundEnclosesTheExactReachableSetOfALinearInclusion) {
  const double eps = 0.05, h = 0.01;
  FlowpipeOptions o;
  o.step_s = h;
  const auto with_input = FlowStepConstants<1, 4>::make(h, {eps});
  const auto without = FlowStepConstants<1, 4>::make(h);
  Zonotope<1> z = Zonotope<1>::of_box({Interval(0.9, 1.1)});
  Zonotope<1> z0 = z;
  for (int k = 1; k <= 200; ++k) {
    std::array<Interval, 1> over;
    ASSERT_EQ((flowpipe_step<1, 4>(LinearDecay{}, z, with_input, o, (k - 1) * h, over)), "");
    ASSERT_EQ((flowpipe_step<1, 4>(LinearDecay{}, z0, without, o, (k - 1) * h, over)), "");
    const double t = k * h, d = std::exp(-t);
    const double lo = 0.9 * d - eps * (1.0 - d), hi = 1.1 * d + eps * (1.0 - d);
    const Interval box = z.hull()[0];
    EXPECT_LE(box.lo(), lo) << t;
    EXPECT_GE(box.hi(), hi) << t;
    EXPECT_LE(box.width(), (hi - lo) * 1.01) << t;
    EXPECT_FALSE(z0.hull()[0].lo() <= lo && z0.hull()[0].hi() >= hi) << t;
  }
}

TEST(FlowpipeTest, BadOptionsNameTheKey) {
  FlowpipeOptions o;
  o.step_s = 0.0;
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("flowpipe.step_s"), std::string::npos);
  }
  o = FlowpipeOptions{};
  o.max_generators = 0;
  EXPECT_THROW(o.validate(), InvalidInput);
}

}  // namespace
}  // namespace qc
