// SPDX-License-Identifier: MIT
#include "quadcert/loops/inner_loop_error_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quadcert/core/interval.h"
#include "quadcert/core/interval_jet.h"
#include "quadcert/model/fal_jet.h"

namespace qc {
namespace {

AdrcAxisParams roll() { return table2_adrc_params()[kRoll]; }

/// One sample of the physical loop from (v, z1, x1, z2, f) with ω constant over the sample
/// and the reference stepping by dv, and the errors before and after it.
struct PhysicalSample {
  InnerLoopErrorsOf<double> before, after;
  InnerLoopErrorInputsOf<double> inputs;
};
PhysicalSample physical(const AdrcAxisParams& p, double b, double T, double v, double z1, double x1,
                        double z2, double f, double omega, double dv) {
  InnerLoopStepperOf<double> loop(p, b, T);
  loop.reset({x1, z1, z2});
  // f(t_k + s) = f + ω s: ∫f = T f + ω T²/2, f[k+1] = f + ω T.
  loop.advance(v, {f, T * f + omega * T * T / 2.0});
  const InnerLoopStateOf<double> n = loop.state();
  const double f_next = f + omega * T, v_next = v + dv;
  return {{v - z1, z1 - x1, z2 - f},
          {v_next - n.z1, n.z1 - n.x1, n.z2 - f_next},
          {f, dv, omega * T, omega * T * T / 2.0}};
}

// GIVEN physical states with arbitrary offsets of (v, z1, x1) and f, b = b0 or not, WHEN the
// error map runs from their errors and the sample's inputs, THEN it gives the physical loop's
// next errors (to rounding): F depends on the errors and inputs only.
TEST(InnerLoopErrorMapTest, AgreesWithThePhysicalLoopFromAnyOffset) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double b : {500.0, 650.0}) {
    for (int i = 0; i < 200; ++i) {
      const double off = 50.0 * u(rng);
      const double v = off + u(rng), z1 = off + 0.5 * u(rng), x1 = z1 + 0.02 * u(rng);
      const double f = 30.0 * u(rng), z2 = f + 2.0 * u(rng);
      const PhysicalSample s =
          physical(roll(), b, 1e-3, v, z1, x1, z2, f, 300.0 * u(rng), 0.01 * u(rng));
      const InnerLoopErrorsOf<double> y =
          inner_loop_error_map<double>(roll(), b, 1e-3, s.before, s.inputs);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(y[k], s.after[k], 1e-11 * (1.0 + std::fabs(off) + std::fabs(f))) << k;
      }
    }
  }
}

// GIVEN b = b0, THEN the map does not depend on f[k] (file comment), to rounding.
TEST(InnerLoopErrorMapTest, WithExactB0TheMapDoesNotDependOnF) {
  const InnerLoopErrorsOf<double> x{0.02, 1e-3, 0.3};
  const auto y0 = inner_loop_error_map<double>(roll(), 500.0, 1e-3, x, {0.0, 1e-3, 0.2, 1e-4});
  const auto y1 = inner_loop_error_map<double>(roll(), 500.0, 1e-3, x, {80.0, 1e-3, 0.2, 1e-4});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(y0[k], y1[k], 1e-12) << k;
}

// GIVEN the origin (every fal on its linear branch, slope δ^(α-1) = 10 for δ = 0.01), THEN the
// jet's Jacobian is the matrix derived by hand from (14), (16)-(17) and (20) with ρ = b/b0:
//   ζ'  = (1 - T α1 s2) ζ + T β1 e1 + Δv
//   e1' = (1 - ρ) T α1 s2 ζ + (1 - T β1) e1 + ρ T e2 + (ρ - 1) T f - ΔI
//   e2' = -T β2 s1 e1 + e2 - Δf
// (s1 = δ1^(α-1), s2 = δ2^(σ1-1)).
TEST(InnerLoopErrorMapTest, LinearPartIsTheHandDerivedMatrix) {
  using J = IntervalJet<7>;
  const AdrcAxisParams p = roll();
  const double T = 1e-3, b = 650.0, rho = b / p.eso.b0;
  const double s1 = 10.0, s2 = 10.0;
  const double a1 = p.nlsef.alpha1, b1 = p.eso.beta1, b2 = p.eso.beta2;
  const InnerLoopErrorsOf<J> x{J::variable(Interval(0.0), 0), J::variable(Interval(0.0), 1),
                               J::variable(Interval(0.0), 2)};
  const InnerLoopErrorInputsOf<J> in{J::variable(Interval(0.0), 3), J::variable(Interval(0.0), 4),
                                     J::variable(Interval(0.0), 5), J::variable(Interval(0.0), 6)};
  const auto y = inner_loop_error_map<J>(p.cast<J>(), J(b), J(T), x, in);
  const double expected[3][7] = {
      {1.0 - T * a1 * s2, T * b1, 0.0, 0.0, 1.0, 0.0, 0.0},
      {(1.0 - rho) * T * a1 * s2, 1.0 - T * b1, rho * T, (rho - 1.0) * T, 0.0, 0.0, -1.0},
      {0.0, -T * b2 * s1, 1.0, 0.0, 0.0, -1.0, 0.0}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 7; ++j) {
      EXPECT_NEAR(y[i].derivative(j).mid(), expected[i][j], 1e-12) << i << "," << j;
      EXPECT_LT(y[i].derivative(j).width(), 1e-12) << i << "," << j;
    }
  }
}

// The split evaluation (command, then the update with that torque) is the map itself.
TEST(InnerLoopErrorMapTest, TheTwoHalvesMakeTheMap) {
  const InnerLoopErrorsOf<double> x{0.3, -2e-3, 0.7};
  const InnerLoopErrorInputsOf<double> in{5.0, 1e-3, 0.2, 1e-4};
  InnerLoopErrorStepOf<double> step(roll(), 520.0, 1e-3, x, in);
  const auto split = step.finish(step.torque());
  const auto whole = inner_loop_error_map<double>(roll(), 520.0, 1e-3, x, in);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(split[k], whole[k]);
}

// GIVEN a box of errors, THEN the interval map's enclosure contains the double map at sampled
// points of the box.
TEST(InnerLoopErrorMapTest, IntervalMapContainsPointRuns) {
  const AdrcAxisParams p = roll();
  const InnerLoopErrorsOf<Interval> X{Interval(-0.05, 0.08), Interval(-2e-3, 3e-3),
                                      Interval(-0.5, 0.4)};
  const InnerLoopErrorInputsOf<Interval> P{Interval(0.0), Interval(-1e-3, 1e-3),
                                           Interval(-0.3, 0.3), Interval(-1.5e-4, 1.5e-4)};
  const auto Y =
      inner_loop_error_map<Interval>(p.cast<Interval>(), Interval(500.0), Interval(1e-3), X, P);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto pick = [&](const Interval& i) { return i.lo() + u(rng) * (i.hi() - i.lo()); };
  for (int n = 0; n < 1000; ++n) {
    const auto y =
        inner_loop_error_map<double>(p, 500.0, 1e-3, {pick(X[0]), pick(X[1]), pick(X[2])},
                                     {0.0, pick(P[1]), pick(P[2]), pick(P[3])});
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(Y[k].contains(y[k])) << k;
  }
}

}  // namespace
}  // namespace qc
