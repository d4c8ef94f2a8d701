// SPDX-License-Identifier: MIT
#include "quadcert/loops/inner_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"

namespace qc {
namespace {

InnerLoopOptions roll_options() {
  InnerLoopOptions o;
  o.params = table2_adrc_params()[kRoll];
  o.b_true = o.params.eso.b0;
  o.sample_period_s = 1e-3;
  o.reference = {0.0, 1.0, 0.0};  // v = 0
  return o;
}

/// Runs `n` samples from `x0` with a constant f (∫f over a period = f·T) and returns the state.
template <class S>
InnerLoopStateOf<S> run_constant_f(const InnerLoopOptions& o, const InnerLoopStateOf<S>& x0,
                                   double f, long n) {
  InnerLoopStepperOf<S> loop(o);
  loop.reset(x0);
  for (long k = 0; k < n; ++k) loop.step(k, {S(f), S(f * o.sample_period_s)});
  return loop.state();
}

// GIVEN a constant total disturbance f and v = 0 with b = b0, the fixed point of the sampled
// loop is derived from its equations: the ESO update (17) is stationary only where
// fal(e1) = 0, i.e. e1 = 0; (16) then asks z2 + b0·u = 0, and (20) gives b0·u = α1·fal(ζ) - z2,
// so ζ = 0, z1 = v = 0, x1 = z1 = 0; the plant (14) is stationary where f + b·u = 0, so
// z2 = -b0·u = f. Table 2's roll loop reaches it (ω = 0: the error system is GAS,
// proofs/eso_condition.md) within 3 s.
TEST(InnerLoopTest, ConstantDisturbanceDrivesTheLoopToItsDerivedFixedPoint) {
  const double f = 10.0;
  const InnerLoopStateOf<double> end =
      run_constant_f<double>(roll_options(), {0.5, 0.0, 0.0}, f, 3000);
  EXPECT_NEAR(end.x1, 0.0, 1e-6);
  EXPECT_NEAR(end.z1, 0.0, 1e-6);
  EXPECT_NEAR(end.z2, f, 1e-4 * f);
}

// The sample reports the state before the update and the command (20) that state gives, and the
// observables are their definitions: ζ = v - z1, e1 = z1 - x1, e2 = z2 - f, V3 = ½ζ², V3' the
// closed form of the proof.
TEST(InnerLoopTest, SampleReportsTheStateBeforeTheUpdateAndItsObservables) {
  InnerLoopOptions o = roll_options();
  o.reference = {1.0, 2.0, 0.3};
  InnerLoopStepper loop(o);
  loop.reset({0.2, 0.1, -3.0});
  const InnerLoopSample s = loop.step(7, {4.0, 4.0e-3});
  EXPECT_EQ(s.t_s, 7.0 * o.sample_period_s);
  EXPECT_EQ(s.x1, 0.2);
  EXPECT_EQ(s.z1, 0.1);
  EXPECT_EQ(s.z2, -3.0);
  EXPECT_EQ(s.f, 4.0);
  EXPECT_DOUBLE_EQ(s.v, std::sin(2.0 * kPi * 2.0 * s.t_s + 0.3));
  EXPECT_EQ(s.torque_Nm, nlsef(o.params.nlsef, o.params.eso.b0, s.v, 0.1, -3.0));
  const InnerLoopObservables ob = inner_loop_observables(o.params, s);
  EXPECT_EQ(ob.zeta, s.v - 0.1);
  EXPECT_EQ(ob.e1, 0.1 - 0.2);
  EXPECT_EQ(ob.e2, -3.0 - 4.0);
  EXPECT_EQ(ob.v3, 0.5 * ob.zeta * ob.zeta);
  EXPECT_EQ(ob.drive, s.v_dot + o.params.eso.beta1 * ob.e1);
  EXPECT_EQ(ob.v3_dot_closed,
            inner_loop_v3_dot_closed_form(o.params.eso, o.params.nlsef, ob.zeta, s.v_dot, ob.e1));
  // The plant moved by the exact zero-order-hold step: x1 + ∫f + b·u·T.
  EXPECT_DOUBLE_EQ(loop.state().x1, 0.2 + (4.0e-3 + o.b_true * s.torque_Nm * o.sample_period_s));
}

// On an AD scalar the stepper differentiates the loop: ∂x1[N]/∂x1[0] and ∂z2[N]/∂z1[0] match
// central differences of the double loop (N = 50 samples; fal's derivative jumps at its knees
// |e| = δ, which a perturbation of h = 1e-6 moves by no sample here).
TEST(InnerLoopTest, AutoDiffDerivativesMatchCentralDifferences) {
  const InnerLoopOptions o = roll_options();
  const long n = 50;
  const InnerLoopStateOf<double> x0{0.5, 0.2, 1.0};
  const InnerLoopStateOf<AutoDiff> xa{make_variable(x0.x1, 3, 0), make_variable(x0.z1, 3, 1),
                                      make_variable(x0.z2, 3, 2)};
  const InnerLoopStateOf<AutoDiff> end = run_constant_f<AutoDiff>(o, xa, 10.0, n);
  const double h = 1e-6;
  const auto run_x1 = [&](double dx1, double dz1) {
    return run_constant_f<double>(o, {x0.x1 + dx1, x0.z1 + dz1, x0.z2}, 10.0, n);
  };
  const double fd_x1 = (run_x1(h, 0.0).x1 - run_x1(-h, 0.0).x1) / (2.0 * h);
  const double fd_z2 = (run_x1(0.0, h).z2 - run_x1(0.0, -h).z2) / (2.0 * h);
  EXPECT_EQ(end.x1.value(), run_x1(0.0, 0.0).x1);
  EXPECT_NEAR(end.x1.derivatives()(0), fd_x1, 1e-6 * (1.0 + std::abs(fd_x1)));
  EXPECT_NEAR(end.z2.derivatives()(1), fd_z2, 1e-6 * (1.0 + std::abs(fd_z2)));
}

// On intervals the stepper encloses the loop: from a box of initial states (x1 ± 1e-4, z ± 1e-4)
// and a box of constant f, 5 samples of the interval loop CONTAIN the double loop run from
// random points of the boxes. Five, because plain interval iteration of this map loses the
// dependency between z1 and x1 (e1 = z1 - x1 with β1·T = 1.4): the widths grow about tenfold per
// two samples (x1: 0.017 after 5 samples, 63 after 20), so a longer horizon would make the
// containment trivially true. A set-valued analysis of the loop needs a method that keeps the
// dependency (affine forms, zonotopes, Lohner's QR); this stepper is its one model of the loop.
TEST(InnerLoopTest, IntervalLoopContainsTheDoubleRunsFromItsBox) {
  const InnerLoopOptions o = roll_options();
  const long n = 5;
  const double r = 1e-4, f_lo = 9.0, f_hi = 11.0, T = o.sample_period_s;
  const InnerLoopStateOf<double> c{0.5, 0.2, 1.0};
  InnerLoopStepperOf<Interval> box_loop(o);
  box_loop.reset(
      {Interval(c.x1 - r, c.x1 + r), Interval(c.z1 - r, c.z1 + r), Interval(c.z2 - r, c.z2 + r)});
  const Interval f(f_lo, f_hi);
  for (long k = 0; k < n; ++k) box_loop.step(k, {f, f * Interval(T)});
  const InnerLoopStateOf<Interval> enc = box_loop.state();
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> u(-r, r), uf(f_lo, f_hi);
  for (int trial = 0; trial < 200; ++trial) {
    const double fv = uf(rng);
    InnerLoopStepper loop(o);
    loop.reset({c.x1 + u(rng), c.z1 + u(rng), c.z2 + u(rng)});
    for (long k = 0; k < n; ++k) loop.step(k, {fv, fv * T});
    const InnerLoopStateOf<double> p = loop.state();
    ASSERT_TRUE(enc.x1.lo() <= p.x1 && p.x1 <= enc.x1.hi()) << trial;
    ASSERT_TRUE(enc.z1.lo() <= p.z1 && p.z1 <= enc.z1.hi()) << trial;
    ASSERT_TRUE(enc.z2.lo() <= p.z2 && p.z2 <= enc.z2.hi()) << trial;
  }
}

}  // namespace
}  // namespace qc
