// SPDX-License-Identifier: MIT
#include "quadcert/estimators/test_signals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {
namespace {

/// Composite Simpson with n (even) intervals: an independent check of SignalSpec::integral.
double simpson(const SignalSpec& s, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = s.value(a) + s.value(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * s.value(a + i * h);
  return sum * h / 3.0;
}

TEST(TestSignalsTest, IntegralsAgreeWithIndependentQuadrature) {
  // Simpson with 2000 intervals over one 2 ms step has error ~ h^4 f'''' << 1e-12 here.
  SignalSpec step;
  SignalSpec ramp;
  ramp.kind = SignalKind::kRamp;
  SignalSpec sine;
  sine.kind = SignalKind::kSine;
  sine.frequency_hz = 50.0;
  SignalSpec chirp;
  chirp.kind = SignalKind::kChirp;
  for (const auto& s : {step, ramp, sine, chirp}) {
    for (double t0 : {0.0, 0.3, 0.951}) {
      EXPECT_NEAR(s.integral(t0, t0 + 0.002), simpson(s, t0, t0 + 0.002, 2000), 1e-12)
          << to_string(s.kind) << " t0 = " << t0;
    }
  }
}

TEST(TestSignalsTest, RecordedSignalIsPiecewiseLinearWithExactIntegral) {
  SignalSpec s;
  s.kind = SignalKind::kRecorded;
  s.recorded = {0.0, 1.0, -1.0, 2.0};
  s.recorded_period_s = 0.001;
  EXPECT_DOUBLE_EQ(s.value(0.001), 1.0);
  EXPECT_DOUBLE_EQ(s.value(0.0015), 0.0);
  // ∫ over [0.0005, 0.0025] by hand, piece by piece of the linear interpolant:
  // [0.5, 1] ms: f from 0.5 to 1, area 0.5e-3·0.75; [1, 2] ms: 1 -> -1, area 0;
  // [2, 2.5] ms: -1 -> 0.5, area 0.5e-3·(-0.25). Total 0.5e-3·0.5 = 2.5e-4.
  EXPECT_NEAR(s.integral(0.0005, 0.0025), 2.5e-4, 1e-15);
}

TEST(TestSignalsTest, CancelDriveHoldsThePlantAtRestUnderAStep) {
  // u = -f/b0 held, f constant: x1[k+1] - x1[k] = A·T + T·b0·(-A/b0) = 0.
  SignalSpec s;
  const auto ser = make_series(s, 0.001, 500.0, DriveMode::kCancel);
  ASSERT_EQ(ser.t.size(), 1001u);
  for (double x : ser.x1) EXPECT_NEAR(x, 0.0, 1e-12);
  for (double u : ser.u) EXPECT_DOUBLE_EQ(u, -10.0 / 500.0);
}

TEST(TestSignalsTest, OpenLoopDriveIntegratesTheDisturbance) {
  // u = 0: x1(kT) = ∫_0^{kT} f = A·kT for the step, slope·(kT)²/2 for the ramp.
  SignalSpec s;
  auto ser = make_series(s, 0.002, 500.0, DriveMode::kOpenLoop);
  EXPECT_NEAR(ser.x1[250], 10.0 * 0.5, 1e-11);
  s.kind = SignalKind::kRamp;
  ser = make_series(s, 0.002, 500.0, DriveMode::kOpenLoop);
  EXPECT_NEAR(ser.x1[500], 0.5 * 10.0 * 1.0, 1e-10);
}

TEST(TestSignalsTest, NoiseSequenceIsSeededAndStandardNormal) {
  constexpr std::size_t kN = 20000;
  const auto a = standard_normal_sequence(42, kN);
  EXPECT_EQ(a, standard_normal_sequence(42, kN));
  EXPECT_NE(a, standard_normal_sequence(43, kN));
  double mean = 0.0;
  double sq = 0.0;
  for (double v : a) {
    mean += v;
    sq += v * v;
  }
  mean /= kN;
  // 5 standard errors: 5/sqrt(N) = 0.035 for the mean, 5·sqrt(2/N) = 0.05 for the variance.
  EXPECT_LT(std::abs(mean), 0.035);
  EXPECT_LT(std::abs(sq / kN - 1.0), 0.05);
}

TEST(TestSignalsTest, BadSpecThrows) {
  SignalSpec s;
  s.duration_s = 0.0;
  EXPECT_THROW(make_series(s, 0.001, 500.0, DriveMode::kCancel), InvalidInput);
  SignalSpec r;
  r.kind = SignalKind::kRecorded;
  EXPECT_THROW(make_series(r, 0.001, 500.0, DriveMode::kCancel), InvalidInput);
  EXPECT_THROW(parse_drive_mode("feedback"), InvalidInput);
}

}  // namespace
}  // namespace qc
