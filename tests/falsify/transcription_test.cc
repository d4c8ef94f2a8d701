// SPDX-License-Identifier: MIT
#include "quadcert/falsify/transcription.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/scalar.h"
#include "quadcert/loops/error_system.h"

namespace qc {
namespace {

TEST(TranscriptionTest, AdJacobianOfTheRk4StepMatchesCentralDifferences) {
  const PositionAxisGains g{};
  constexpr double kH = 0.02, kEps = 1e-6;
  for (const auto& [e1, e2, d] : {std::array<double, 3>{0.0, 0.0, 0.0},
                                  {0.3, -0.2, 1.5},
                                  {-1.2, 0.7, -2.0},
                                  {2.5, 1.0, 0.3}}) {
    const StepJacobian sj = error_system_step_jacobian(g, {e1, e2}, d, 0.0, kH);
    const auto step = [&](double a, double b, double c) {
      return error_system_rk4_step<double>(g, std::array<double, 2>{a, b}, 0.0, kH,
                                           [c](double) { return c; });
    };
    const auto base = step(e1, e2, d);
    EXPECT_EQ(sj.next[0], base[0]);
    EXPECT_EQ(sj.next[1], base[1]);
    for (int j = 0; j < 3; ++j) {
      std::array<double, 3> p{e1, e2, d}, m{e1, e2, d};
      p[std::size_t(j)] += kEps;
      m[std::size_t(j)] -= kEps;
      const auto fp = step(p[0], p[1], p[2]), fm = step(m[0], m[1], m[2]);
      for (int i = 0; i < 2; ++i) {
        const double fd = (fp[std::size_t(i)] - fm[std::size_t(i)]) / (2 * kEps);
        // Central differences of a smooth map: error O(eps²) plus rounding O(1e-16/eps).
        EXPECT_NEAR(sj.jacobian[std::size_t(i)][std::size_t(j)], fd, 1e-8) << i << "," << j;
      }
    }
  }
}

TEST(TranscriptionTest, IpoptSolutionResimulatesToTheTranscribedValueNearTheAnalyticSupremum) {
  FalsifyProblem p;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = 4;
  p.error.step_s = 0.02;
  p.error.horizon_s = 40.0;
  p.validate();
  const TranscriptionResult r = transcribe_worst_case(p);
  ASSERT_TRUE(r.solved) << r.status << " " << r.error;
  const Evaluation ev = evaluate(p, r.parameters);
  // The defects are satisfied to Ipopt's tolerance: the re-simulation agrees closely.
  EXPECT_NEAR(ev.value, r.transcribed_value, 1e-6);
  const double sup = std::tan(p.disturbance.bound / p.error.gains.m) / p.error.gains.k;
  EXPECT_GE(ev.value, 0.99 * sup);
  EXPECT_LE(ev.value, sup * (1.0 + 1e-4));
}

TEST(TranscriptionTest, RejectsProblemsItDoesNotTranscribe) {
  FalsifyProblem p;
  p.objective = FalsifyObjective::kV1dot;  // V1' at samples in a moving domain: no transcription
  p.validate();
  EXPECT_THROW(transcribe_worst_case(p), InvalidInput);
  FalsifyProblem q;
  q.disturbance.pieces = 7;  // 2000 steps are not a multiple of 7
  q.validate();
  EXPECT_THROW(transcribe_worst_case(q), InvalidInput);
  FalsifyProblem v;  // v3dot's max over samples outside a moving ζ0* has no transcription
  v.system = FalsifySystem::kInnerLoop;
  v.objective = FalsifyObjective::kV3dot;
  v.validate();
  EXPECT_NE(ipopt_unsupported_reason(v).find("objective v3dot"), std::string::npos);
  EXPECT_THROW(transcribe_worst_case(v), InvalidInput);
  FalsifyProblem k;  // five sinusoids: more than the fixed-size gradient holds
  k.system = FalsifySystem::kInnerLoop;
  k.objective = FalsifyObjective::kM1;
  k.disturbance.kind = DisturbanceClassKind::kSinusoids;
  k.disturbance.sinusoids = 5;
  k.validate();
  EXPECT_NE(ipopt_unsupported_reason(k).find("sinusoids = 5"), std::string::npos);
}

/// The inner-loop problem of proofs/worst_case.md part A (roll, T = 1 ms, |ω| <= W).
FalsifyProblem inner_problem(DisturbanceClassKind kind, int component) {
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kPeakEsoError;
  p.inner.eso_error_component = component;
  p.disturbance.kind = kind;
  p.disturbance.bound = 1000.0;
  p.disturbance.rate_bound = 1e5;
  p.disturbance.pieces = 4;
  p.inner.horizon_s = 0.3;
  p.inner.settle_s = 0.1;
  p.inner.v_amplitude = 0.5;  // a moving reference, so that every term of (20) is exercised
  p.inner.v_frequency_hz = 2.0;
  p.validate();
  return p;
}

/// Checks the AD Jacobian of a piece map against central differences of the double map.
void expect_jacobian_matches_differences(const FalsifyProblem& p, long piece,
                                         const std::vector<double>& x, const std::vector<double>& c,
                                         const std::vector<double>& steps) {
  const PieceJacobian pj = transcription_piece_jacobian(p, piece, x, c);
  const std::vector<double> base = transcription_piece_value(p, piece, x, c);
  ASSERT_EQ(pj.next.size(), base.size());
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_NEAR(pj.next[i], base[i], 1e-12);
  const std::size_t ns = x.size();
  for (std::size_t q = 0; q < ns + c.size(); ++q) {
    std::vector<double> xp = x, xm = x, cp = c, cm = c;
    const double eps = steps[q];
    if (q < ns) {
      xp[q] += eps, xm[q] -= eps;
    } else {
      cp[q - ns] += eps, cm[q - ns] -= eps;
    }
    const auto fp = transcription_piece_value(p, piece, xp, cp);
    const auto fm = transcription_piece_value(p, piece, xm, cm);
    for (std::size_t i = 0; i < ns; ++i) {
      const double fd = (fp[i] - fm[i]) / (2.0 * eps);
      // Central differences: O(eps²) truncation + rounding; relative to the entry's size.
      EXPECT_NEAR(pj.jacobian[i][q], fd, 1e-6 * std::fmax(1.0, std::abs(fd))) << i << "," << q;
    }
  }
}

TEST(TranscriptionTest, InnerLoopPieceJacobianByAdMatchesCentralDifferences) {
  // State (x1, z1, z2, f) away from fal's kinks (|e1| = 0.05 > δ1, |ζ| > δ2), controls ω.
  const std::vector<double> x{0.3, 0.35, 20.0, 15.0};
  const std::vector<double> steps{1e-7, 1e-7, 1e-5, 1e-5, 1e-3, 1e-3};
  expect_jacobian_matches_differences(inner_problem(DisturbanceClassKind::kPiecewiseConstant, 1), 1,
                                      x, {700.0}, steps);
  expect_jacobian_matches_differences(inner_problem(DisturbanceClassKind::kPiecewiseLinear, 1), 2,
                                      x, {-400.0, 800.0}, steps);
}

TEST(TranscriptionTest, ErrorSystemPieceJacobianWithLinearPiecesMatchesCentralDifferences) {
  FalsifyProblem p;
  p.disturbance.kind = DisturbanceClassKind::kPiecewiseLinear;
  p.disturbance.bound = 2.0;
  p.disturbance.pieces = 4;
  p.validate();
  expect_jacobian_matches_differences(p, 1, {0.05, -0.02}, {1.5, -0.5}, {1e-6, 1e-6, 1e-6, 1e-6});
}

TEST(TranscriptionTest, InnerLoopIpoptResimulatesNearTheAnalyticWorstEsoErrors) {
  // proofs/worst_case.md part A: under |ω| <= W the discrete ESO's worst errors are the fixed
  // points of constant ω = ±W: |e1| = W/β2', |e2| = W(β1/β2' - T/2), β2' = β2·δ1^(α-1).
  for (int component : {1, 2}) {
    for (auto kind :
         {DisturbanceClassKind::kPiecewiseConstant, DisturbanceClassKind::kPiecewiseLinear}) {
      FalsifyProblem p = inner_problem(kind, component);
      p.inner.v_amplitude = 0.0;  // the analytic case: v = 0
      const EsoGains& g = p.inner.params.eso;
      const double b2 = g.beta2 * std::pow(g.delta1, g.alpha - 1.0);
      const double w = p.disturbance.bound;
      const double sup =
          component == 1 ? w / b2 : w * (g.beta1 / b2 - 0.5 * p.inner.sample_period_s);
      const TranscriptionResult r = transcribe_worst_case(p);
      SCOPED_TRACE(std::string(to_string(kind)) + " e" + std::to_string(component));
      ASSERT_FALSE(r.parameters.empty()) << r.status << " " << r.error;
      EXPECT_TRUE(r.solved) << r.status;
      const double v = evaluate(p, r.parameters).value;
      EXPECT_GE(v, 0.99 * sup);
      EXPECT_LE(v, sup * (1.0 + 1e-9));
    }
  }
}

/// The inner loop's M1 under lyapunov-check's sinusoid class, reference 1 rad/s at 2 Hz.
FalsifyProblem sinusoid_problem() {
  FalsifyProblem p;
  p.system = FalsifySystem::kInnerLoop;
  p.objective = FalsifyObjective::kM1;
  p.disturbance.kind = DisturbanceClassKind::kSinusoids;
  p.disturbance.sinusoids = 2;
  p.disturbance.bound = 100.0;
  p.disturbance.frequency_lo_hz = 0.1;
  p.disturbance.frequency_hi_hz = 5.0;
  p.inner.horizon_s = 0.6;
  p.inner.settle_s = 0.2;
  p.inner.v_amplitude = 1.0;
  p.inner.v_frequency_hz = 2.0;
  p.validate();
  return p;
}

TEST(TranscriptionTest, SinusoidSingleShootingGradientByAdMatchesCentralDifferences) {
  const FalsifyProblem p = sinusoid_problem();
  const std::vector<double> x{60.0, 3.0, 1.0, -40.0, 1.5, 4.0};
  const std::vector<double> g = transcription_sinusoid_gradient(p, x);
  const std::vector<double> steps{1e-3, 1e-5, 1e-5, 1e-3, 1e-5, 1e-5};
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<double> xp = x, xm = x;
    xp[i] += steps[i];
    xm[i] -= steps[i];
    const double fd =
        (transcription_sinusoid_end_quantity(p, xp) - transcription_sinusoid_end_quantity(p, xm)) /
        (2.0 * steps[i]);
    EXPECT_NEAR(g[i], fd, 1e-5 * std::fmax(1.0, std::abs(fd))) << i;
  }
  // The end quantity is the drive v' + β1·e1 at the last counted sample of the simulation
  // evaluate() runs: at most M1.
  EXPECT_LE(std::abs(transcription_sinusoid_end_quantity(p, x)), evaluate(p, x).value + 1e-12);
}

TEST(TranscriptionTest, SinusoidIpoptStaysBelowTheM1BoundOfItsClass) {
  // proofs/worst_case.md part A: M1 <= max|v'| + β1·W/β2' with W = Σ|A_j| = K·A.
  const FalsifyProblem p = sinusoid_problem();
  const TranscriptionResult r = transcribe_worst_case(p);
  ASSERT_FALSE(r.parameters.empty()) << r.status << " " << r.error;
  const EsoGains& g = p.inner.params.eso;
  const double b2 = g.beta2 * std::pow(g.delta1, g.alpha - 1.0);
  const double w = p.disturbance.sinusoids * p.disturbance.bound;
  const double bound = 2.0 * kPi * p.inner.v_frequency_hz * p.inner.v_amplitude + g.beta1 * w / b2;
  const double v = evaluate(p, r.parameters).value;
  EXPECT_LE(v, bound * (1.0 + 1e-9));
  // No disturbance gives M1 = max|v'| = 4π·(1 - O(T²)); the worst one adds most of β1·W/β2'.
  EXPECT_GE(v, 2.0 * kPi * p.inner.v_frequency_hz * p.inner.v_amplitude + 0.5 * g.beta1 * w / b2)
      << r.status;
}

}  // namespace
}  // namespace qc
