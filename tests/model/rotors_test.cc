// SPDX-License-Identifier: MIT
#include "quadcert/model/rotors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "quadcert/core/affine_form.h"
#include "quadcert/core/autodiff.h"
#include "quadcert/core/interval.h"

namespace qc {
namespace {

TEST(RotorsTest, AllocationInvertsTheMixingMatrix) {
  const RotorParams r{};
  const Wrench<double> cmd{4.905, {0.01, -0.02, 0.001}};
  const auto w = speed_sq_from_wrench(r, cmd);
  const auto back = wrench_from_speed_sq(r, w);
  EXPECT_NEAR(back.thrust_N, cmd.thrust_N, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back.torque_Nm[i], cmd.torque_Nm[i], 1e-14);
}

// On affine forms (reach/sampled_loop.h) an unclamped allocation applies the command form
// itself (mixing∘inverse = id on the reals) and Ω_r by the Σw-free identity; at random points of
// the forms the double allocation's Ω_r lies in the form's range, which stays narrow (the Σw
// sensitivity 1/k_f ≈ 8e5 does not leak into it).
TEST(RotorsTest, AllocationOnAffineFormsAppliesTheCommandAndEnclosesTheGyroSpeed) {
  const RotorParams r{};
  const std::vector<std::array<double, 4>> g{
      {0.05, 1e-4, 0.0, 0.0}, {0.0, 2e-4, -1e-4, 0.0}, {0.0, 0.0, 0.0, 1e-5}};
  const auto form = [&](double c, std::size_t i) { return AffineForm::of(c, g, i); };
  const Wrench<AffineForm> cmd{form(4.905, 0), {form(0.01, 1), form(-0.02, 2), form(0.001, 3)}};
  const AllocationOf<AffineForm> a = allocate(r, cmd);
  ASSERT_FALSE(a.saturated);
  EXPECT_EQ(a.applied.thrust_N.centre(), cmd.thrust_N.centre());
  EXPECT_EQ(a.applied.torque_Nm[1].coefficient(2), cmd.torque_Nm[1].coefficient(2));
  const Interval gyro = a.gyro_speed_rad_s.range();
  EXPECT_LT(gyro.width(), 1.0);  // the four-square-root form's range is ~100 rad/s wide
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const std::array<double, 3> e{unit(rng), unit(rng), unit(rng)};
    const auto at = [&](double c, std::size_t i) {
      return c + g[0][i] * e[0] + g[1][i] * e[1] + g[2][i] * e[2];
    };
    const Allocation d =
        allocate(r, Wrench<double>{at(4.905, 0), {at(0.01, 1), at(-0.02, 2), at(0.001, 3)}});
    EXPECT_TRUE(gyro.contains(d.gyro_speed_rad_s)) << d.gyro_speed_rad_s;
  }
}

TEST(RotorsTest, MixingMatrixRowsAreThePlusLayout) {
  // Notes §3: M1 = L kf (w4 - w2), M2 = L kf (w3 - w1), M3 = km (-w1 + w2 - w3 + w4).
  const RotorParams r{};
  const auto only4 = wrench_from_speed_sq<double>(r, {0.0, 0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(only4.thrust_N, r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[0], r.arm_length_m * r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[1], 0.0);
  EXPECT_DOUBLE_EQ(only4.torque_Nm[2], r.drag_coeff_N_m_s2);
  const auto only1 = wrench_from_speed_sq<double>(r, {1.0, 0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(only1.torque_Nm[1], -r.arm_length_m * r.thrust_coeff_N_s2);
  EXPECT_DOUBLE_EQ(only1.torque_Nm[2], -r.drag_coeff_N_m_s2);
}

TEST(RotorsTest, UnsaturatedAllocationAppliesTheCommand) {
  const RotorParams r{};
  // Hover: w = mg/(4 kf) for every rotor, Ω = sqrt(w) ~ 1011 rad/s < Ω_max.
  const Allocation a = allocate(r, {0.5 * 9.81, {0.0, 0.0, 0.0}});
  EXPECT_FALSE(a.saturated);
  for (double s : a.speed_rad_s) EXPECT_NEAR(s, std::sqrt(0.5 * 9.81 / (4 * 1.2e-6)), 1e-9);
  EXPECT_NEAR(a.gyro_speed_rad_s, 0.0, 1e-9);
  EXPECT_NEAR(a.applied.thrust_N, 0.5 * 9.81, 1e-12);
}

TEST(RotorsTest, ClampingKeepsSpeedsInRangeAndFlagsSaturation) {
  const RotorParams r{};
  // A roll torque larger than L kf Ω_max² = 0.6 N·m cannot be produced.
  const Allocation a = allocate(r, {4.905, {5.0, 0.0, 0.0}});
  EXPECT_TRUE(a.saturated);
  for (double s : a.speed_rad_s) {
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, r.max_speed_rad_s);
  }
  // With w2 clamped to 0 and w4 to Ω_max², the applied roll torque is the largest possible.
  EXPECT_NEAR(a.applied.torque_Nm[0],
              r.arm_length_m * r.thrust_coeff_N_s2 * r.max_speed_rad_s * r.max_speed_rad_s, 1e-12);
  // The applied wrench is the wrench of the clamped speeds.
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) w[i] = a.speed_rad_s[i] * a.speed_rad_s[i];
  const auto expected = wrench_from_speed_sq(r, w);
  EXPECT_NEAR(a.applied.thrust_N, expected.thrust_N, 1e-9);
}

TEST(RotorsTest, NegativeThrustClampsToZeroSpeeds) {
  const Allocation a = allocate(RotorParams{}, {-1.0, {0.0, 0.0, 0.0}});
  EXPECT_TRUE(a.saturated);
  EXPECT_DOUBLE_EQ(a.applied.thrust_N, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Allocation on AD and intervals (the same template as on double).

/// Hover thrust of the default vehicle, m·g [N], and its squared speed per rotor mg/(4 k_f).
constexpr double kHoverThrustN = 0.5 * 9.81;

Wrench<Interval> box(const Wrench<double>& lo, const Wrench<double>& hi) {
  Wrench<Interval> w;
  w.thrust_N = Interval(lo.thrust_N, hi.thrust_N);
  for (int i = 0; i < 3; ++i) w.torque_Nm[i] = Interval(lo.torque_Nm[i], hi.torque_Nm[i]);
  return w;
}

// GIVEN boxes of commanded wrenches: around hover (no clamp), straddling w2 = 0 (a roll torque
// near 2·L·k_f·w_hover = 0.3066 N·m), straddling w_i = Ω_max² for every rotor (thrust near
// 4·k_f·Ω_max² = 19.2 N), straddling zero thrust, and one wholly beyond the roll limit
// WHEN they are allocated on intervals
// THEN every output encloses the double allocation of random points of the box, and the
// interval's saturated flag is true whenever some sampled point saturates (possibly saturated).
TEST(RotorsTest, IntervalAllocationContainsTheDoubleAllocationOfEveryPointOfTheBox) {
  const RotorParams r{};
  struct Case {
    const char* name;
    Wrench<double> lo, hi;
    bool expect_possibly_saturated;
  };
  const Case cases[] = {
      {"hover", {4.8, {-0.01, -0.01, -0.001}}, {5.0, {0.01, 0.01, 0.001}}, false},
      {"straddles w2 = 0", {4.905, {0.29, -0.001, 0.0}}, {4.905, {0.32, 0.001, 0.0}}, true},
      {"straddles w_max", {18.5, {-0.001, 0.0, -0.001}}, {20.0, {0.001, 0.0, 0.001}}, true},
      {"straddles zero thrust", {-0.5, {0.0, 0.0, 0.0}}, {0.5, {0.0, 0.0, 0.0}}, true},
      {"beyond the roll limit", {4.9, {5.0, 0.0, 0.0}}, {4.91, {6.0, 0.0, 0.0}}, true},
  };
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto pick = [&](double lo, double hi) { return lo + u(rng) * (hi - lo); };
  for (const Case& c : cases) {
    const AllocationOf<Interval> a = allocate(r, box(c.lo, c.hi));
    EXPECT_EQ(a.saturated, c.expect_possibly_saturated) << c.name;
    for (int n = 0; n < 2000; ++n) {
      Wrench<double> p;
      p.thrust_N = pick(c.lo.thrust_N, c.hi.thrust_N);
      for (int i = 0; i < 3; ++i) p.torque_Nm[i] = pick(c.lo.torque_Nm[i], c.hi.torque_Nm[i]);
      const Allocation d = allocate(r, p);
      ASSERT_TRUE(a.applied.thrust_N.contains(d.applied.thrust_N)) << c.name;
      for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(a.applied.torque_Nm[i].contains(d.applied.torque_Nm[i])) << c.name << i;
      for (int i = 0; i < 4; ++i)
        ASSERT_TRUE(a.speed_rad_s[i].contains(d.speed_rad_s[i])) << c.name << i;
      ASSERT_TRUE(a.gyro_speed_rad_s.contains(d.gyro_speed_rad_s)) << c.name;
      if (d.saturated) {
        ASSERT_TRUE(a.saturated) << c.name;
      }
    }
  }
}

// A box straddling a clamp bound gives the hull of the clamped and unclamped parts: with a
// roll torque box straddling w2 = 0, rotor 2's speed interval starts at exactly 0 (the clamp)
// and reaches the unclamped sqrt(w2) of the lower torque; with a thrust box straddling w_max
// every speed interval ends at exactly Ω_max.
TEST(RotorsTest, IntervalClampOfABoxStraddlingABoundIsTheHull) {
  const RotorParams r{};
  const Wrench<double> lo{4.905, {0.29, 0.0, 0.0}}, hi{4.905, {0.32, 0.0, 0.0}};
  const AllocationOf<Interval> a = allocate(r, box(lo, hi));
  EXPECT_EQ(a.speed_rad_s[1].lo(), 0.0);
  const double w2_at_lo = speed_sq_from_wrench(r, lo)[1];
  ASSERT_GT(w2_at_lo, 0.0);
  EXPECT_TRUE(a.speed_rad_s[1].contains(std::sqrt(w2_at_lo)));
  const AllocationOf<Interval> b =
      allocate(r, box({18.5, {0.0, 0.0, 0.0}}, {20.0, {0.0, 0.0, 0.0}}));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(b.speed_rad_s[i].hi(), r.max_speed_rad_s) << i;
  // The thrust of four rotors at Ω_max, up to the outward rounding of k_f·Σw.
  EXPECT_DOUBLE_EQ(b.applied.thrust_N.hi(),
                   4.0 * r.thrust_coeff_N_s2 * r.max_speed_rad_s * r.max_speed_rad_s);
}

// AD through the allocation, against the mixing's hand derivatives. Unclamped at hover:
// w_i = F/(4 k_f) + ..., so ∂Ω_i/∂F = 1/(8 k_f Ω_i) and ∂F_applied/∂F = 1. With a roll torque
// beyond the limit (w2 < 0 and w4 > Ω_max², both clamped), rotors 2 and 4 are constants:
// ∂M1_applied/∂M1 = 0, ∂Ω2/∂F = ∂Ω4/∂F = 0, and the thrust comes from w1 + w3 = F/(2 k_f) + ...
// alone: ∂F_applied/∂F = k_f·2·(1/(4 k_f)) = 1/2.
TEST(RotorsTest, AutoDiffAllocationHasTheMixingDerivativesAndZeroWhereClamped) {
  const RotorParams r{};
  const auto seeded = [](double thrust, double roll) {
    Wrench<AutoDiff> w;
    w.thrust_N = make_variable(thrust, 2, 0);
    w.torque_Nm = {make_variable(roll, 2, 1), AutoDiff(0.0), AutoDiff(0.0)};
    return w;
  };
  const AllocationOf<AutoDiff> hover = allocate(r, seeded(kHoverThrustN, 0.0));
  EXPECT_FALSE(hover.saturated);
  EXPECT_NEAR(hover.applied.thrust_N.derivative(0), 1.0, 1e-12);
  EXPECT_NEAR(hover.applied.torque_Nm[0].derivative(1), 1.0, 1e-12);
  for (int i = 0; i < 4; ++i) {
    const double omega = hover.speed_rad_s[i].value();
    EXPECT_NEAR(hover.speed_rad_s[i].derivative(0), 1.0 / (8.0 * r.thrust_coeff_N_s2 * omega),
                1e-9 / (8.0 * r.thrust_coeff_N_s2 * omega));
  }
  const AllocationOf<AutoDiff> sat = allocate(r, seeded(kHoverThrustN, 5.0));
  EXPECT_TRUE(sat.saturated);
  EXPECT_EQ(sat.applied.torque_Nm[0].derivative(1), 0.0);
  EXPECT_EQ(sat.speed_rad_s[1].derivative(0), 0.0);
  EXPECT_EQ(sat.speed_rad_s[3].derivative(0), 0.0);
  EXPECT_NEAR(sat.applied.thrust_N.derivative(0), 0.5, 1e-12);
  // The values are the double allocation's.
  const Allocation d = allocate(r, Wrench<double>{kHoverThrustN, {5.0, 0.0, 0.0}});
  EXPECT_EQ(sat.applied.thrust_N.value(), d.applied.thrust_N);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(sat.speed_rad_s[i].value(), d.speed_rad_s[i]);
}

// A NaN command stays NaN on double (the simulator's divergence check sees it) and counts as
// saturated; on AD the value stays NaN as well.
TEST(RotorsTest, NanCommandStaysNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Allocation d = allocate(RotorParams{}, Wrench<double>{nan, {0.0, 0.0, 0.0}});
  EXPECT_TRUE(std::isnan(d.applied.thrust_N));
  EXPECT_TRUE(d.saturated);
  const AllocationOf<AutoDiff> a =
      allocate(RotorParams{}, Wrench<AutoDiff>{AutoDiff(nan), {0.0, 0.0, 0.0}});
  EXPECT_TRUE(std::isnan(a.applied.thrust_N.value()));
}

}  // namespace
}  // namespace qc
