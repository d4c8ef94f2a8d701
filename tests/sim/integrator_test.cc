// SPDX-License-Identifier: MIT
#include "quadcert/sim/integrator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qc {
namespace {

PlantState<double> tumbling_state() {
  return {0.0, 0.0, 1.0, 0.5, -0.3, 0.2, 0.3, -0.2, 0.1, 2.0, -1.5, 1.0};
}

HeldInputPlant tumbling_plant(const VehicleParams& v) {
  PlantInput<double> in;
  in.wrench = {6.0, {0.02, -0.01, 0.004}};
  in.gyro_speed_rad_s = 150.0;
  return {&v, nullptr, in};
}

double max_abs_diff(const PlantState<double>& a, const PlantState<double>& b) {
  double m = 0.0;
  for (int i = 0; i < kStateSize; ++i) m = std::fmax(m, std::abs(a[i] - b[i]));
  return m;
}

// RK4 is fourth order: halving the step divides the global error by 2^4 = 16. Measured over
// 0.4 s of a tumbling vehicle (gyroscopic coupling, rotated thrust) with 8, 16, 32 steps
// against a 1024-step reference, the ratios must be near 16 (between 12 and 20).
TEST(IntegratorTest, Rk4ConvergesAtFourthOrder) {
  const VehicleParams v{};
  const auto plant = tumbling_plant(v);
  auto run = [&](int substeps) {
    IntegratorOptions o;
    o.substeps = substeps;
    auto x = tumbling_state();
    integrate_interval(o, plant, x, 0.0, 0.4);
    return x;
  };
  const auto ref = run(1024);
  const double e8 = max_abs_diff(run(8), ref), e16 = max_abs_diff(run(16), ref),
               e32 = max_abs_diff(run(32), ref);
  EXPECT_GT(e8 / e16, 12.0);
  EXPECT_LT(e8 / e16, 20.0);
  EXPECT_GT(e16 / e32, 12.0);
  EXPECT_LT(e16 / e32, 20.0);
}

TEST(IntegratorTest, Dopri5MeetsItsTolerance) {
  const VehicleParams v{};
  const auto plant = tumbling_plant(v);
  IntegratorOptions fine;
  fine.substeps = 1024;
  auto ref = tumbling_state();
  integrate_interval(fine, plant, ref, 0.0, 0.4);
  IntegratorOptions o;
  o.method = IntegratorMethod::kDopri5;
  o.abs_tol = 1e-10;
  o.rel_tol = 1e-10;
  auto x = tumbling_state();
  integrate_interval(o, plant, x, 0.0, 0.4);
  EXPECT_LT(max_abs_diff(x, ref), 1e-7);
}

TEST(IntegratorTest, ConstantVelocityIsIntegratedExactly) {
  // No thrust, no gravity effect on x: ẍ = 0 with zero attitude, so x(t) = x0 + v t.
  const VehicleParams v{};
  HeldInputPlant plant{&v, nullptr, {}};
  PlantState<double> x{};
  x[kVx] = 2.0;
  integrate_interval(IntegratorOptions{}, plant, x, 0.0, 0.5);
  EXPECT_NEAR(x[kX], 1.0, 1e-14);
  // z free-falls: z = -g t²/2 (RK4 is exact for polynomials of degree <= 4).
  EXPECT_NEAR(x[kZ], -0.5 * v.gravity_m_s2 * 0.25, 1e-14);
}

}  // namespace
}  // namespace qc
