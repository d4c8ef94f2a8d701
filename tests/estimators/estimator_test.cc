// SPDX-License-Identifier: MIT
#include "quadcert/estimators/estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "quadcert/core/error.h"
#include "quadcert/model/fal.h"

namespace qc {
namespace {

constexpr double kT = 0.001;
constexpr double kB0 = 500.0;

EstimatorOptions options_of(EstimatorKind kind, double t = kT) {
  EstimatorOptions o;
  o.kind = kind;
  o.sample_period_s = t;
  o.linear.omega0_rad_s = 700.0;  // β1 = 2ω0 = 1400, Table 2's β1
  return o;
}

const EstimatorKind kAllKinds[] = {EstimatorKind::kNonlinearEuler, EstimatorKind::kNonlinearHeun,
                                   EstimatorKind::kLinearEuler, EstimatorKind::kLinearZoh};

TEST(EstimatorTest, EachEstimatorConvergesToConstantDisturbance) {
  // GIVEN f = 10 rad/s² constant, the plant held at rest by u = -f/b0 (so y = x1 = 0 exactly),
  // z starting at 0 (error e2 = -10). Every estimator's linearised error map at T = 1 ms has
  // spectral radius <= 0.78 (DiscreteStabilityTest), so after 1000 samples the error is below
  // 10·C·0.78^1000 ~ 1e-100·C: at rounding level for any modest transient constant C.
  // WHEN run for 1 s, THEN |z2 - f| < 1e-9 and |z1 - x1| < 1e-9.
  constexpr double kF = 10.0;
  constexpr double kBound = 1e-9;
  for (auto kind : kAllKinds) {
    auto est = make_estimator(options_of(kind));
    est->reset(0.0, 0.0);
    for (int k = 0; k < 1000; ++k) est->update(0.0, -kF / kB0);
    EXPECT_LT(std::abs(est->z2() - kF), kBound) << est->name();
    EXPECT_LT(std::abs(est->z1()), kBound) << est->name();
  }
}

TEST(EstimatorTest, LinearEulerErrorDecaysAtTheRateOfItsDiscreteErrorMap) {
  // Forward Euler of the linear ESO, plant at rest (y = 0, u = -f/b0): the error e = (z1, z2-f)
  // obeys e[k+1] = M e[k] with M = I + T·A, A = [[-2ω0, 1], [-ω0², 0]]. M = λI + N with
  // λ = 1 - ω0T and N = T(A + ω0 I) nilpotent (N² = 0), hence exactly
  //   e[k] = λ^k e0 + k λ^(k-1) N e0.
  constexpr double kW = 700.0;
  constexpr double kF = 3.0;
  const double lambda = 1.0 - kW * kT;
  const double n[2][2] = {{-kW * kT, kT}, {-kW * kW * kT, kW * kT}};
  const double e0[2] = {0.5, -kF};  // z1 = 0.5, z2 = 0
  auto est = make_estimator(options_of(EstimatorKind::kLinearEuler));
  est->reset(0.5, 0.0);
  for (int k = 1; k <= 40; ++k) {
    est->update(0.0, -kF / kB0);
    const double lk = std::pow(lambda, k);
    const double lk1 = k * std::pow(lambda, k - 1);
    const double ex1 = lk * e0[0] + lk1 * (n[0][0] * e0[0] + n[0][1] * e0[1]);
    const double ex2 = lk * e0[1] + lk1 * (n[1][0] * e0[0] + n[1][1] * e0[1]);
    EXPECT_NEAR(est->z1(), ex1, 1e-12) << "k = " << k;
    EXPECT_NEAR(est->z2() - kF, ex2, 1e-11) << "k = " << k;
  }
}

TEST(EstimatorTest, ZohEqualsTheContinuousSolutionAtSampleInstants) {
  // With f constant and u = -f/b0 (plant at rest, y = x1 = 0 held exactly), the continuous
  // observer's error obeys ė = A e, whose solution is, A having the double eigenvalue -ω0,
  //   e(t) = e^(-ω0 t) (I + t (A + ω0 I)) e0.
  // The ZOH-exact discretisation must reproduce e(kT) at every sample, T = 2 ms.
  constexpr double kW = 700.0;
  constexpr double kF = -4.0;
  constexpr double t = 0.002;
  const double e0[2] = {0.2, -kF};
  auto est = make_estimator(options_of(EstimatorKind::kLinearZoh, t));
  est->reset(0.2, 0.0);
  for (int k = 1; k <= 30; ++k) {
    est->update(0.0, -kF / kB0);
    const double tk = k * t;
    const double d = std::exp(-kW * tk);
    const double ex1 = d * ((1.0 - kW * tk) * e0[0] + tk * e0[1]);
    const double ex2 = d * (-kW * kW * tk * e0[0] + (1.0 + kW * tk) * e0[1]);
    EXPECT_NEAR(est->z1(), ex1, 1e-12) << "k = " << k;
    EXPECT_NEAR(est->z2() - kF, ex2, 1e-10) << "k = " << k;
  }
}

TEST(EstimatorTest, ZohTransitionEqualsEigenMatrixExponential) {
  // An independent computation: Eigen's (unsupported) MatrixFunctions exp(A·T) (Padé with
  // scaling and squaring). Its error on this defective, badly scaled matrix (entries up to
  // ω0²T ~ 4500) is a few 1e-12 relative to the largest entry: tolerance 1e-10 of that entry.
  for (double w : {100.0, 700.0, 1500.0}) {
    for (double t : {0.001, 0.002}) {
      Eigen::Matrix2d a;
      a << -2.0 * w, 1.0, -w * w, 0.0;
      const Eigen::Matrix2d expected = (a * t).exp();
      LinearEsoGains g;
      g.omega0_rad_s = w;
      const Matrix2d phi = zoh_transition(g, t);
      const double scale = expected.cwiseAbs().maxCoeff();
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          EXPECT_NEAR(phi[i][j], expected(i, j), 1e-10 * scale) << "w = " << w << ", T = " << t;
        }
      }
    }
  }
}

TEST(EstimatorTest, NonlinearEulerWrapperIsBitIdenticalToNonlinearEso) {
  // GIVEN the simulator's qc::NonlinearEso and the wrapper, both with Table 2 roll gains,
  // WHEN fed the same varying measurements and inputs (inside and outside fal's linear region),
  // THEN z1 and z2 agree bit for bit at every sample.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  EstimatorOptions o = options_of(EstimatorKind::kNonlinearEuler);
  NonlinearEso reference(o.nonlinear, o.sample_period_s);
  auto est = make_estimator(o);
  reference.reset(0.1, -2.0);
  est->reset(0.1, -2.0);
  for (int k = 0; k < 5000; ++k) {
    const double y = std::sin(0.01 * k) + n(rng);
    const double u = 0.01 * std::cos(0.003 * k);
    reference.update(y, u);
    est->update(y, u);
    ASSERT_EQ(est->z1(), reference.z1()) << "k = " << k;
    ASSERT_EQ(est->z2(), reference.z2()) << "k = " << k;
  }
}

TEST(EstimatorTest, HeunStepMatchesTheSecondOrderTaylorMapInTheLinearRegion) {
  // With δ1 = 1 (every error below is in fal's linear region, fal(e) = e·δ1^(α-1) = e), y = 0,
  // u = 0: one Heun step maps z to (I + T A + (T A)²/2) z with A = [[-β1, 1], [-β2, 0]].
  EstimatorOptions o = options_of(EstimatorKind::kNonlinearHeun);
  o.nonlinear.delta1 = 1.0;
  const double b1 = o.nonlinear.beta1 * kT;
  const double b2 = o.nonlinear.beta2 * kT;  // T·β2
  // T A = [[-b1, T], [-b2, 0]];  (T A)² = [[b1² - T b2, -b1 T], [b1 b2, -T b2]]
  const double m00 = 1.0 - b1 + 0.5 * (b1 * b1 - kT * b2);
  const double m01 = kT - 0.5 * b1 * kT;
  const double m10 = -b2 + 0.5 * b1 * b2;
  const double m11 = 1.0 - 0.5 * kT * b2;
  auto est = make_estimator(o);
  est->reset(0.01, 0.3);
  est->update(0.0, 0.0);
  EXPECT_NEAR(est->z1(), m00 * 0.01 + m01 * 0.3, 1e-15);
  EXPECT_NEAR(est->z2(), m10 * 0.01 + m11 * 0.3, 1e-13);
}

TEST(EstimatorTest, FactoryNamesRoundTripAndBadOptionsThrow) {
  for (auto kind : kAllKinds) {
    EXPECT_EQ(parse_estimator_kind(to_string(kind)), kind);
    EXPECT_EQ(make_estimator(options_of(kind))->name(), to_string(kind));
  }
  EXPECT_THROW(parse_estimator_kind("kalman"), InvalidInput);
  auto o = options_of(EstimatorKind::kLinearZoh);
  o.sample_period_s = 0.0;
  EXPECT_THROW(make_estimator(o), InvalidInput);
  o = options_of(EstimatorKind::kLinearEuler);
  o.linear.omega0_rad_s = -1.0;
  EXPECT_THROW(make_estimator(o), InvalidInput);
  o = options_of(EstimatorKind::kNonlinearHeun);
  o.nonlinear.beta2 = 0.0;
  EXPECT_THROW(make_estimator(o), InvalidInput);
}

// ---------------------------------------------------------------------------------------------
// The contract every estimator must meet (one suite over every kind, as Crocoddyl runs one
// suite over every model). Each property is derived, not measured:
//  - reset(z1, z2) sets the state, and a run after reset repeats the first run bit for bit
//    (the estimator keeps no other state);
//  - no NaN or infinity over a long run with a bounded chirp measurement and noise;
//  - with f = 0 and a constant input u the plant is ẋ1 = b0·u: every estimator settles (its
//    error map is stable, so z2 stops moving), and the forward-Euler ones attribute nothing
//    to f: at their fixed point fal(e1) = 0, so e1 = 0 and z2 = f = 0 exactly. (Heun and the
//    ZOH form hold y over the interval while x1 ramps, which leaves an O(T) bias: not part of
//    the contract.)
//  - on a ramp f = r·t (ω = r constant) every estimator's error settles and does not grow;
//    for the forward-Euler ones it settles at the fixed point of (18)-(19), fal(e1) = -r/β2,
//    e2 = β1·e1 (linear ESO: fal(e1) = e1, β2 = ω0²).

bool is_forward_euler(EstimatorKind k) {
  return k == EstimatorKind::kNonlinearEuler || k == EstimatorKind::kLinearEuler;
}

class EstimatorContract : public ::testing::TestWithParam<EstimatorKind> {};

TEST_P(EstimatorContract, ResetSetsTheStateAndRepeatsARun) {
  auto est = make_estimator(options_of(GetParam()));
  est->reset(0.25, -3.0);
  EXPECT_EQ(est->z1(), 0.25);
  EXPECT_EQ(est->z2(), -3.0);
  std::vector<double> first;
  for (int k = 0; k < 300; ++k) {
    est->update(std::sin(0.01 * k), 0.001 * std::cos(0.03 * k));
    first.push_back(est->z2());
  }
  est->reset(0.25, -3.0);
  for (int k = 0; k < 300; ++k) {
    est->update(std::sin(0.01 * k), 0.001 * std::cos(0.03 * k));
    ASSERT_EQ(est->z2(), first[std::size_t(k)]) << est->name() << " sample " << k;
  }
}

TEST_P(EstimatorContract, StaysFiniteOnANoisyChirp) {
  auto est = make_estimator(options_of(GetParam()));
  est->reset(0.0, 0.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int k = 0; k < 5000; ++k) {
    const double t = k * kT;
    est->update(std::sin(2.0 * kPi * (1.0 + 5.0 * t) * t) + noise(rng), 0.0);
    ASSERT_TRUE(std::isfinite(est->z1()) && std::isfinite(est->z2())) << est->name() << " " << k;
  }
}

TEST_P(EstimatorContract, InputEntersThroughB0) {
  auto est = make_estimator(options_of(GetParam()));
  est->reset(0.0, 0.0);
  const double u = 0.002;  // b0·u = 1 rad/s²
  double z2_1s = 0.0;
  for (int k = 0; k < 2000; ++k) {
    if (k == 1000) z2_1s = est->z2();
    est->update(kB0 * u * k * kT, u);
  }
  EXPECT_NEAR(est->z2(), z2_1s, 1e-6) << est->name();
  if (is_forward_euler(GetParam())) {
    EXPECT_NEAR(est->z2(), 0.0, 1e-6) << est->name();
  }
}

TEST_P(EstimatorContract, RampErrorSettlesAndDoesNotGrow) {
  auto est = make_estimator(options_of(GetParam()));
  est->reset(0.0, 0.0);
  const double r = 50.0;  // f = r·t [rad/s²]; the plant held at x1 = 0 by u = -f/b0
  double err_1s = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    const double f = r * k * kT;
    if (k == 1000) err_1s = est->z2() - f;
    if (k == 2000) {
      EXPECT_NEAR(est->z2() - f, err_1s, 1e-6 * r) << est->name();
    }
    est->update(0.0, -f / kB0);
  }
  const EstimatorOptions o = options_of(GetParam());
  const double e1 =
      is_nonlinear(o.kind)
          ? -fal_inverse_nonnegative(r / o.nonlinear.beta2, o.nonlinear.alpha, o.nonlinear.delta1)
          : -r / o.linear.beta2();
  const double beta1 = is_nonlinear(o.kind) ? o.nonlinear.beta1 : o.linear.beta1();
  if (is_forward_euler(GetParam())) {
    EXPECT_NEAR(err_1s, beta1 * e1, 1e-6 * std::abs(beta1 * e1)) << est->name();
  }
}

std::string kind_test_name(const ::testing::TestParamInfo<EstimatorKind>& param_info) {
  std::string n = to_string(param_info.param);
  for (auto& c : n) c = (c == '-') ? '_' : c;
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryEstimator, EstimatorContract, ::testing::ValuesIn(kAllKinds),
                         kind_test_name);

}  // namespace
}  // namespace qc
