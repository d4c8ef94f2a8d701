// SPDX-License-Identifier: MIT
#include "falsify/transcription.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "falsify/error_system.h"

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
  const TranscriptionResult r = transcribe_peak_position_error(p);
  ASSERT_TRUE(r.solved) << r.status << " " << r.error;
  const Evaluation ev = evaluate(p, r.controls);
  // The defects are satisfied to Ipopt's tolerance: the re-simulation agrees closely.
  EXPECT_NEAR(ev.value, r.transcribed_value, 1e-6);
  const double sup = std::tan(p.disturbance.bound / p.error.gains.m) / p.error.gains.k;
  EXPECT_GE(ev.value, 0.99 * sup);
  EXPECT_LE(ev.value, sup * (1.0 + 1e-4));
}

TEST(TranscriptionTest, RejectsProblemsItDoesNotTranscribe) {
  FalsifyProblem p;
  p.disturbance.kind = DisturbanceClassKind::kSinusoids;
  p.validate();
  EXPECT_THROW(transcribe_peak_position_error(p), InvalidInput);
  FalsifyProblem q;
  q.disturbance.pieces = 7;  // 2000 steps are not a multiple of 7
  q.validate();
  EXPECT_THROW(transcribe_peak_position_error(q), InvalidInput);
}

}  // namespace
}  // namespace qc
