// SPDX-License-Identifier: MIT
// Every equation that is a templated free function, instantiated on double, qc::AutoDiff,
// qc::Interval and qc::MpfiInterval (issue 8 §1), with the checks of tests/support/
// typed_equation.h: AD against finite differences; containment of the 128-bit MPFI values and
// of the double values at points of boxes in the Interval and MPFI enclosures of the boxes
// (boxes of three sizes about each point, the point box included); widths that shrink with the
// box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "../support/typed_equation.h"
#include "control/eso.h"
#include "control/nlsef.h"
#include "control/outer_loop.h"
#include "control/position_law.h"
#include "control/target_angles.h"
#include "loops/inner_loop_lyapunov.h"
#include "loops/position_lyapunov.h"
#include "model/fal.h"
#include "model/plant.h"

namespace qc {
namespace {

using typed_equation::expect_ad_matches_fd;
using typed_equation::expect_encloses_around;
using typed_equation::expect_interval_encloses;
using typed_equation::expect_widths_shrink;

/// Random points per box (three boxes per equation). Sanitised builds run the same boxes on
/// fewer points.
#ifdef QUADCERT_SANITIZED
constexpr int kSamples = 12;
#else
constexpr int kSamples = 50;
#endif
constexpr std::uint64_t kSeed = 20191201;
/// Finite-difference step, relative to the input's magnitude where that exceeds 1.
constexpr double kFdStep = 1e-6;
/// Central differences with h = 1e-6·max(1, |x_i|) on these smooth functions: truncation
/// h²·|f'''|/6 plus rounding eps·|f|/h, both below 1e-6 relative to max(1, |f'|).
constexpr double kFdTol = 1e-6;

std::vector<double> fd_steps(const std::vector<double>& x0) {
  std::vector<double> h;
  for (double v : x0) h.push_back(kFdStep * std::max(1.0, std::fabs(v)));
  return h;
}

/// Runs the three checks on one equation at x0, with boxes of radii `radii` (and radii/16, and
/// the point box) about it.
template <class F>
void check_equation(const std::string& name, F f, const std::vector<double>& x0,
                    const std::vector<double>& radii) {
  expect_ad_matches_fd(name, f, x0, fd_steps(x0), kFdTol);
  expect_encloses_around(name, f, x0, radii, kSamples, kSeed);
  expect_widths_shrink(name, f, x0, radii);
}

/// The same with radius r on every input.
template <class F>
void check_equation(const std::string& name, F f, const std::vector<double>& x0, double r) {
  check_equation(name, f, x0, std::vector<double>(x0.size(), r));
}

const PositionAxisGains kGains;  // Table 1 (x)
const EsoGains kEso;
const NlsefGains kNlsef;

TEST(EquationsTypedTest, PositionLawNineTen) {
  check_equation(
      "(9)/(10)",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{position_virtual_control(kGains, x[0], x[1], 0.3)};
      },
      {0.2, -0.4}, 0.01);
}

// The project's z law (notes §3) is (9)/(10) with the z gains: the same function, other gains.
TEST(EquationsTypedTest, ZLawIsThePositionLawWithTheZGains) {
  const PositionAxisGains z = PositionGains{}.axis[2];
  check_equation(
      "z law",
      [&z](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{position_virtual_control(z, x[0], x[1], 0.0)};
      },
      {-0.6, 0.25}, 0.01);
}

TEST(EquationsTypedTest, TargetAnglesElevenTwelveBothForms) {
  for (TargetAngleForm form : {TargetAngleForm::kPrinted, TargetAngleForm::kExact}) {
    check_equation(
        "(11)/(12)",
        [form](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          const TargetAttitude<S> t = target_attitude(x[0], x[1], x[2], x[3], 9.81, form);
          return std::vector<S>{t.roll_rad, t.pitch_rad, t.thrust_accel};
        },
        {0.8, -0.5, 0.3, 0.4}, 0.01);
  }
}

TEST(EquationsTypedTest, EsoSixteenSeventeenOnBothFalBranches) {
  for (double z1 : {0.5, 0.003}) {  // |e1| > δ1 and |e1| < δ1
    check_equation(
        "(16)-(17)",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          const auto d = eso_rhs(kEso, x[0], x[1], x[2], x[3]);
          return std::vector<S>{d[0], d[1]};
        },
        {z1, 2.0, 0.0, 0.1}, 1e-4);
  }
}

TEST(EquationsTypedTest, EsoErrorSystemEighteenNineteenAndItsEulerMapOnBothFalBranches) {
  for (double e1 : {0.4, -0.004}) {  // |e1| > δ1 and |e1| < δ1
    check_equation(
        "(18)-(19)",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          const auto d = eso_error_rhs(kEso, x[0], x[1], x[2]);
          const auto e = eso_error_euler_step(kEso, 1e-3, x[0], x[1], x[2]);
          return std::vector<S>{d[0], d[1], e[0], e[1]};
        },
        {e1, -1.5, 3.0}, 1e-4);
  }
}

TEST(EquationsTypedTest, OuterLoopPdTwentyFour) {
  const OuterLoopGains g{};
  check_equation(
      "(24)",
      [&g](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{outer_loop_pd(g, x[0], x[1], x[2], 1e-3)};
      },
      {0.05, 2e-4, -0.3}, 1e-3);
}

TEST(EquationsTypedTest, FalAndNlsefTwenty) {
  check_equation(
      "fal",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{fal(x[0], 0.5, 0.01), fal(x[0], 0.25, 0.01)};
      },
      {0.3}, 0.01);
  check_equation(
      "(20)",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{nlsef(kNlsef, kEso.b0, x[0], x[1], x[2])};
      },
      {1.0, 0.4, 3.0}, 0.01);
}

TEST(EquationsTypedTest, V1AndItsDerivatives) {
  check_equation(
      "V1",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{position_v1(kGains, x[0], x[1]),
                              position_v1_dot_along(kGains, x[0], x[1], x[2]),
                              position_v1_dot_closed_form(kGains, x[0], x[1])};
      },
      {0.3, -0.2, 0.5}, 0.01);
}

TEST(EquationsTypedTest, V3AndItsClosedFormDerivative) {
  check_equation(
      "V3",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        return std::vector<S>{inner_loop_v3(x[0]),
                              inner_loop_v3_dot_closed_form(kEso, kNlsef, x[0], x[1], x[2])};
      },
      {0.2, 1.0, 0.01}, 0.01);
}

TEST(EquationsTypedTest, PlantOneToSix) {
  const VehicleParams p;
  check_equation(
      "(1)-(6)",
      [&p](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        PlantState<S> s{};
        for (int i = 0; i < kStateSize; ++i) s[i] = x[i];
        // Plain constants (an AutoDiff constant has an empty derivative vector, i.e. zeros).
        const auto constant = [](double c) { return S(c); };
        PlantInput<S> in;
        in.wrench.thrust_N = x[kStateSize];
        in.wrench.torque_Nm = {constant(0.01), constant(-0.02), constant(0.005)};
        in.gyro_speed_rad_s = constant(3.0);
        in.force_N = {constant(0.0), constant(0.0), constant(0.0)};
        in.torque_Nm = in.force_N;
        PlantState<S> ds{};
        plant_rhs(p, s, in, ds);
        return std::vector<S>(ds.begin(), ds.end());
      },
      {0.1, 0.2, 1.0, 0.3, -0.1, 0.2, 0.05, -0.1, 0.3, 0.2, -0.3, 0.1, 20.0}, 0.01);
}

}  // namespace
}  // namespace qc
