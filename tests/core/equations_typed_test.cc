// SPDX-License-Identifier: MIT
// Every equation that is a templated free function, instantiated on double, qc::AutoDiff,
// qc::Interval and qc::MpfiInterval (issue 8 §1), with the checks of tests/support/
// typed_equation.h: AD against finite differences; containment of the 128-bit MPFI values and
// of the double values at points of boxes in the Interval and MPFI enclosures of the boxes
// (boxes of three sizes about each point, the point box included); widths that shrink with the
// box. Each equation with gains runs twice: with the gains as double constants, and with the
// gains as entries of the input vector, so that they vary over the boxes like the states (the
// fal exponents α, σ1 stay fixed doubles, by design). TypedEquationCheckerTest at the end shows
// that the containment check reports wrong enclosures.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "../support/typed_equation.h"
#include "quadcert/control/eso.h"
#include "quadcert/control/nlsef.h"
#include "quadcert/control/outer_loop.h"
#include "quadcert/control/position_law.h"
#include "quadcert/control/target_angles.h"
#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/loops/position_lyapunov.h"
#include "quadcert/model/fal.h"
#include "quadcert/model/plant.h"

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
/// Finite-difference step, relative to the input's magnitude where that exceeds 1 (the gains
/// β2 = 2.9e4, b0 = 500 are inputs too).
constexpr double kFdStep = 1e-6;
/// Central differences with h = 1e-6·max(1, |x_i|) on these smooth functions: truncation
/// h²·|f'''|/6 plus rounding eps·|f|/h, both below 1e-6 relative to max(1, |f'|).
constexpr double kFdTol = 1e-6;
/// Radius of the gain boxes, relative to the gain: 1 %.
constexpr double kGainBoxRel = 0.01;

std::vector<double> fd_steps(const std::vector<double>& x0) {
  std::vector<double> h;
  for (double v : x0) h.push_back(kFdStep * std::max(1.0, std::fabs(v)));
  return h;
}

/// Radii of the boxes about x0: `state_radii` for the leading inputs (states), then
/// kGainBoxRel·|x0_i| for the gains that follow them.
std::vector<double> states_then_gains(const std::vector<double>& x0,
                                      const std::vector<double>& state_radii) {
  std::vector<double> r = state_radii;
  for (std::size_t i = state_radii.size(); i < x0.size(); ++i) {
    r.push_back(kGainBoxRel * std::fabs(x0[i]));
  }
  return r;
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

// ---- The same equations with their gains as inputs: the gains vary over the boxes (±1 %)
// like the states, as in the certifier's boxes of gains. The gain structs are built from the
// input vector, the fal exponents α = σ1 = 0.5 stay fixed doubles.

TEST(EquationsTypedTest, PositionLawNineTenWithIntervalGains) {
  // x = (x̃1, x̃2, m, n, k, l, ẍ^d); outputs τ and the saturation bound (m + n)·π/2.
  const std::vector<double> x0{0.2, -0.4, 5.0, 0.5, 2.3, 7.5, 0.3};
  check_equation(
      "(9)/(10), interval gains",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        const PositionAxisGainsOf<S> g{x[2], x[3], x[4], x[5]};
        return std::vector<S>{position_virtual_control(g, x[0], x[1], x[6]), g.saturation_bound()};
      },
      x0, states_then_gains(x0, {0.01, 0.01}));
}

TEST(EquationsTypedTest, V1ItsGradientAndItsClosedFormDerivativeWithIntervalGains) {
  // x = (x̃1, x̃2, m, n, k, l); outputs V1, ∇V1 and the proof's closed form of V1'.
  // (position_v1_gradient, position_v1_dot_along and position_v1_dot_closed_form take double
  // gains; their templated kernels *_given_atan(s) are what the certifier evaluates.)
  const std::vector<double> x0{0.3, -0.2, 5.0, 0.5, 2.3, 7.5};
  check_equation(
      "V1, interval gains",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        using std::atan;
        const PositionAxisGainsOf<S> g{x[2], x[3], x[4], x[5]};
        const S atan_s = atan(sliding_argument(g, x[0], x[1]));
        const S atan_w = atan(velocity_argument(g, x[1]));
        const auto grad = position_v1_gradient_given_atans(g, x[1], atan_s, atan_w);
        return std::vector<S>{position_v1(g, x[0], x[1]), grad[0], grad[1],
                              position_v1_dot_closed_form_given_atan(g, x[1], atan_s, atan_w)};
      },
      x0, states_then_gains(x0, {0.01, 0.01}));
}

TEST(EquationsTypedTest, EsoSixteenSeventeenWithIntervalGainsOnBothFalBranches) {
  // x = (z1, z2, x1, u, β1, β2, b0, δ1); outputs ż1, ż2 and the margin β2 - ¾β1² of [30].
  for (double z1 : {0.5, 0.003}) {  // |e1| > δ1 and |e1| < δ1 over the whole box
    const std::vector<double> x0{z1, 2.0, 0.0, 0.1, 1.4e3, 2.9e4, 5.0e2, 0.01};
    check_equation(
        "(16)-(17), interval gains",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          const EsoGainsOf<S> g{x[4], x[5], x[6], S(0.5), x[7]};
          const auto d = eso_rhs(g, x[0], x[1], x[2], x[3]);
          return std::vector<S>{d[0], d[1], eso_condition_margin(g)};
        },
        x0, states_then_gains(x0, {1e-4, 1e-4, 1e-4, 1e-4}));
  }
}

TEST(EquationsTypedTest, EsoErrorSystemAndItsEulerMapWithIntervalGainsOnBothFalBranches) {
  // x = (e1, e2, ω, β1, β2, δ1); outputs (18)-(19) and the Euler map at T = 1 ms.
  for (double e1 : {0.4, -0.004}) {  // |e1| > δ1 and |e1| < δ1
    const std::vector<double> x0{e1, -1.5, 3.0, 1.4e3, 2.9e4, 0.01};
    check_equation(
        "(18)-(19), interval gains",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          EsoGainsOf<S> g;
          g.beta1 = x[3];
          g.beta2 = x[4];
          g.delta1 = x[5];
          const auto d = eso_error_rhs(g, x[0], x[1], x[2]);
          const auto e = eso_error_euler_step(g, 1e-3, x[0], x[1], x[2]);
          return std::vector<S>{d[0], d[1], e[0], e[1]};
        },
        x0, states_then_gains(x0, {1e-4, 1e-4, 1e-4}));
  }
}

TEST(EquationsTypedTest, NlsefTwentyWithIntervalGainsOnBothFalBranches) {
  // x = (v, z1, z2, α1, δ2, b0); output u of (20).
  for (double v : {1.0, 0.404}) {  // ζ = v - z1 = 0.6 > δ2 and 0.004 < δ2
    const std::vector<double> x0{v, 0.4, 3.0, 15.0, 0.01, 5.0e2};
    check_equation(
        "(20), interval gains",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          const NlsefGainsOf<S> g{x[3], S(0.5), x[4]};
          return std::vector<S>{nlsef(g, x[5], x[0], x[1], x[2])};
        },
        x0, states_then_gains(x0, {1e-3, 1e-3, 1e-3}));
  }
}

TEST(EquationsTypedTest, OuterLoopPdTwentyFourWithIntervalGains) {
  // x = (ε, Δρ, rate, kp, T_D); output v of (24) at T = 1 ms.
  const std::vector<double> x0{0.05, 2e-4, -0.3, 1.0, 0.1};
  check_equation(
      "(24), interval gains",
      [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        const OuterLoopGainsOf<S> g{x[3], x[4]};
        return std::vector<S>{outer_loop_pd(g, x[0], x[1], x[2], 1e-3)};
      },
      x0, states_then_gains(x0, {1e-3, 1e-5, 1e-3}));
}

TEST(EquationsTypedTest, V3ZetaDotV3DotAndConditionTwentyThreeWithIntervalGainsOnBothFalBranches) {
  // x = (ζ, v', e1, β1, α1, δ2, M1, ζ0); outputs V3, the drive v' + β1·e1, ζ', the closed-form
  // V3' and the margin of (23), α1·fal(ζ0) - M1.
  for (const auto& [zeta, zeta0] : {std::pair{0.2, 0.1}, std::pair{0.004, 0.005}}) {
    const std::vector<double> x0{zeta, 1.0, 0.01, 1.4e3, 15.0, 0.01, 10.0, zeta0};
    check_equation(
        "V3/(23), interval gains",
        [](const auto& x) {
          using S = std::decay_t<decltype(x[0])>;
          EsoGainsOf<S> eso;
          eso.beta1 = x[3];
          const NlsefGainsOf<S> nl{x[4], S(0.5), x[5]};
          return std::vector<S>{inner_loop_v3(x[0]), inner_loop_drive(eso, x[1], x[2]),
                                inner_loop_zeta_dot(eso, nl, x[0], x[1], x[2]),
                                inner_loop_v3_dot_closed_form(eso, nl, x[0], x[1], x[2]),
                                condition23_margin(nl, x[6], x[7])};
        },
        x0, states_then_gains(x0, {1e-3, 1e-2, 1e-4}));
  }
}

/// fal(e, α, δ) with δ an input, for α = 1/2 (sqrt branch) and 1/4 (pow branch).
template <class S>
std::vector<S> fal_with_delta_input(const std::vector<S>& x) {
  return {fal(x[0], 0.5, x[1]), fal(x[0], 0.25, x[1])};
}

TEST(EquationsTypedTest, FalWithAnIntervalBreakpointOnBothBranches) {
  for (double e : {0.3, -0.004}) {  // |e| > δ and |e| < δ
    const std::vector<double> x0{e, 0.01};
    check_equation(
        "fal, interval δ", [](const auto& x) { return fal_with_delta_input(x); }, x0,
        states_then_gains(x0, {1e-3}));
  }
}

// At the knee e = δ fal is continuous but not differentiable (slopes δ^(α-1) and α·δ^(α-1)),
// so there are no finite differences to compare; the boxes straddle the knee in e and in δ.
TEST(EquationsTypedTest, FalWithAnIntervalBreakpointAcrossTheKnee) {
  const std::vector<double> x0{0.01, 0.01};
  const auto f = [](const auto& x) { return fal_with_delta_input(x); };
  expect_encloses_around("fal at the knee", f, x0, {1e-3, 1e-3}, kSamples, kSeed);
  expect_widths_shrink("fal at the knee", f, x0, {1e-3, 1e-3});
}

// (1)-(6) have no gains (VehicleParams is double only); the wrench, the gyroscopic speed Ω_r
// and the external force and torque, constants in PlantOneToSix, are inputs here.
TEST(EquationsTypedTest, PlantOneToSixWithIntervalInputs) {
  const VehicleParams p;
  // x = (12 states, F, M1..M3, Ω_r, Fx..Fz, external torques 1..3).
  std::vector<double> x0{0.1, 0.2, 1.0, 0.3, -0.1, 0.2, 0.05, -0.1, 0.3, 0.2, -0.3, 0.1};
  for (double u : {20.0, 0.01, -0.02, 0.005, 3.0, 0.4, -0.2, 0.1, 0.002, -0.001, 0.003}) {
    x0.push_back(u);
  }
  check_equation(
      "(1)-(6), interval inputs",
      [&p](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        PlantState<S> s{};
        for (int i = 0; i < kStateSize; ++i) s[i] = x[i];
        PlantInput<S> in;
        in.wrench.thrust_N = x[12];
        in.wrench.torque_Nm = {x[13], x[14], x[15]};
        in.gyro_speed_rad_s = x[16];
        in.force_N = {x[17], x[18], x[19]};
        in.torque_Nm = {x[20], x[21], x[22]};
        PlantState<S> ds{};
        plant_rhs(p, s, in, ds);
        return std::vector<S>(ds.begin(), ds.end());
      },
      x0, states_then_gains(x0, std::vector<double>(kStateSize, 0.01)));
}

// ---- The containment check can fail: wrong enclosures of (9)/(10), each reported as the one
// failure of its check call, naming the violated inclusion.

/// (9)/(10) at the Table 1 gains, with the Interval, MPFI or double evaluation replaced by
/// `wrong` for the scalar it is given (and the correct one for the others).
template <class Wrong>
auto position_law_with(Wrong wrong) {
  return [wrong](const auto& x) {
    using S = std::decay_t<decltype(x[0])>;
    return std::vector<S>{wrong(x, position_virtual_control(kGains, x[0], x[1], 0.3))};
  };
}

const std::vector<Interval> kBox{Interval(0.19, 0.21), Interval(-0.41, -0.39)};
const std::vector<Interval> kPointBox{Interval(0.2), Interval(-0.4)};

TEST(TypedEquationCheckerTest, ReportsAnIntervalEnclosureShrunkToItsMiddleHalf) {
  const auto f = position_law_with([](const auto&, const auto& y) {
    using S = std::decay_t<decltype(y)>;
    if constexpr (std::is_same_v<S, Interval>) {
      const double q = y.width() / 4.0;
      return Interval(y.lo() + q, y.hi() - q);
    } else {
      return y;
    }
  });
  const auto run = [&] { expect_interval_encloses("shrunk", f, kBox, kSamples, kSeed); };
  EXPECT_NONFATAL_FAILURE(run(), "f_M(p) is not inside the Interval enclosure f_I(B)");
}

TEST(TypedEquationCheckerTest, ReportsAnIntervalEvaluationOfADifferentFormula) {
  // +n·atan(l·x̃2) instead of -n·atan(l·x̃2) in the Interval evaluation only: off by
  // 2n·|atan(l·x̃2)| ≈ 1.25 at the box, far more than the box's enclosure is wide.
  const auto f = position_law_with([](const auto& x, const auto& y) {
    using S = std::decay_t<decltype(y)>;
    if constexpr (std::is_same_v<S, Interval>) {
      using std::atan;
      return S(y + 2.0 * kGains.n * atan(kGains.l * x[1]));
    } else {
      return y;
    }
  });
  const auto run = [&] { expect_interval_encloses("other formula", f, kBox, kSamples, kSeed); };
  EXPECT_NONFATAL_FAILURE(run(), "f_M(p) is not inside the Interval enclosure f_I(B)");
}

TEST(TypedEquationCheckerTest, ReportsAPointEnclosureThatIsNotRoundedOutward) {
  // The Interval result collapsed to its midpoint: on the point box this is the double value
  // rounded to nearest, which misses the (irrational) exact value.
  const auto f = position_law_with([](const auto&, const auto& y) {
    using S = std::decay_t<decltype(y)>;
    if constexpr (std::is_same_v<S, Interval>) {
      return Interval(y.mid());
    } else {
      return y;
    }
  });
  const auto run = [&] { expect_interval_encloses("nearest", f, kPointBox, kSamples, kSeed); };
  EXPECT_NONFATAL_FAILURE(run(), "f_M(p) is not inside the Interval enclosure f_I(B)");
}

TEST(TypedEquationCheckerTest, ReportsAnMpfiBoxEnclosureThatIsTheValueAtTheBoxMidpoint) {
  const auto f = position_law_with([](const auto& x, const auto& y) {
    using S = std::decay_t<decltype(y)>;
    if constexpr (std::is_same_v<S, MpfiInterval>) {
      if (x[0].degenerate()) return y;
      const S m0(x[0].mid(), x[0].mid(), typed_equation::kReferenceBits);
      const S m1(x[1].mid(), x[1].mid(), typed_equation::kReferenceBits);
      return S(position_virtual_control(kGains, m0, m1, 0.3));
    } else {
      return y;
    }
  });
  const auto run = [&] { expect_interval_encloses("MPFI midpoint", f, kBox, kSamples, kSeed); };
  EXPECT_NONFATAL_FAILURE(run(), "f_M(p) is not inside the MPFI enclosure f_M(B)");
}

TEST(TypedEquationCheckerTest, ReportsADoubleValueOffByOnePartInATrillion) {
  // 1e-12 relative is thousands of ulps but far inside the enclosures of the boxes of radius
  // 0.01 and 0.01/16: only the point enclosures, a few ulps wide, see it, f_I([p, p]) directly
  // and f_M(B) of the point box through the allowance w(p).
  const auto f = position_law_with([](const auto&, const auto& y) {
    using S = std::decay_t<decltype(y)>;
    if constexpr (std::is_same_v<S, double>) {
      return y * (1.0 + 1e-12);
    } else {
      return y;
    }
  });
  const auto run = [&] {
    expect_encloses_around("double off", f, {0.2, -0.4}, {0.01, 0.01}, kSamples, kSeed);
  };
  EXPECT_NONFATAL_FAILURE(run(), "f(p) is not inside the Interval enclosure f_I([p, p])");
  EXPECT_NONFATAL_FAILURE(run(), "f(p) is not inside the MPFI enclosure f_M(B) widened by w(p)");
}

}  // namespace
}  // namespace qc
