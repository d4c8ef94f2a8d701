// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/claim_judgement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace qc {
namespace {

const ClaimEntry& find(const std::vector<ClaimEntry>& v, const std::string& id) {
  for (const auto& c : v)
    if (c.id == id) return c;
  throw std::runtime_error("no claim " + id);
}

/// One closed-loop run whose x axis deviates from τ by `dev` at one sample.
ClosedLoopRun run_with_accel_deviation(double dev) {
  ClosedLoopRun r;
  r.v1[0].samples = 10;
  r.accel_err_at[0].offer(std::abs(dev), SamplePoint{1.0, {0.1, 0.2, 0.3, 0.4}, dev}, 24);
  r.accel_err_rms[0] = std::abs(dev) / 2.0;
  r.accel_finite[0] = std::isfinite(dev);
  return r;
}

TEST(ClaimJudgementTest, IdealAttitudeIsJudgedAgainstTheNamedFractionOfTheSaturationBound) {
  const PositionAxisGains g{};  // S = (m + n)·π/2
  const double sat = g.saturation_bound();
  LyapunovCheckOptions o;
  // The committed paper-sim report: 9.77 m/s² on x against S = 8.64 m/s²: violated.
  const ClaimEntry over =
      ideal_attitude_claim({run_with_accel_deviation(1.13 * sat)}, 0, g, o, "adrc");
  EXPECT_EQ(over.verdict, Verdict::kViolated);
  EXPECT_DOUBLE_EQ(over.threshold, sat);
  EXPECT_FALSE(over.threshold_name.empty());
  ASSERT_TRUE(over.counterexample.has_value());
  EXPECT_EQ(*over.counterexample->trajectory, 24);
  const ClaimEntry under =
      ideal_attitude_claim({run_with_accel_deviation(0.6 * sat)}, 0, g, o, "adrc");
  EXPECT_EQ(under.verdict, Verdict::kHoldsApproximately);
  EXPECT_NEAR(under.margin, 0.4 * sat, 1e-12);
  o.ideal_attitude_tolerance = 0.5;  // the option moves the threshold
  const ClaimEntry strict =
      ideal_attitude_claim({run_with_accel_deviation(0.6 * sat)}, 0, g, o, "adrc");
  EXPECT_EQ(strict.verdict, Verdict::kViolated);
  EXPECT_DOUBLE_EQ(strict.threshold, 0.5 * sat);
}

TEST(ClaimJudgementTest, NonFiniteAccelerationIsNotJudgedNeverViolated) {
  ClosedLoopRun r = run_with_accel_deviation(1.0);
  r.accel_finite[0] = false;
  const ClaimEntry c =
      ideal_attitude_claim({r}, 0, PositionAxisGains{}, LyapunovCheckOptions{}, "adrc");
  EXPECT_EQ(c.verdict, Verdict::kNotJudged);
  EXPECT_EQ(c.reason, kNonFiniteEvaluation);
}

TEST(ClaimJudgementTest, BoundedOmegaIsJudgedAgainstItsAPrioriBoundOrNotJudged) {
  InnerReduce r;
  InnerLoopStats s;
  s.samples = 100;
  s.omega_max = 10.0;
  r.add(s);
  r.add_omega_bound(10.0, 12.0, 5);
  EXPECT_EQ(bounded_omega_claim(r, "ideal-inner-loop", "roll", true).verdict, Verdict::kHolds);
  r.add_omega_bound(13.0, 12.0, 6);  // a trajectory beyond its bound
  const ClaimEntry bad = bounded_omega_claim(r, "ideal-inner-loop", "roll", true);
  EXPECT_EQ(bad.verdict, Verdict::kViolated);
  EXPECT_DOUBLE_EQ(bad.value, 13.0 / 12.0);
  EXPECT_EQ(*bad.counterexample->trajectory, 6);
  const ClaimEntry closed = bounded_omega_claim(r, "closed-loop", "roll", false);
  EXPECT_EQ(closed.verdict, Verdict::kNotJudged);
  EXPECT_FALSE(closed.reason.empty());
}

TEST(ClaimJudgementTest, TheDifferencingAllowanceIsRoundingOnlyAndScalesAsOneOverT) {
  OmegaSignal w;
  w.f0 = 10.0;
  w.amplitude = {100.0};
  w.frequency_hz = {1.0};
  w.phase_rad = {0.0};
  const double a1 = omega_difference_allowance(w, 1e-3);
  const double a2 = omega_difference_allowance(w, 2e-3);
  EXPECT_GT(a1, 0.0);
  EXPECT_NEAR(a1 / a2, 2.0, 1e-12);
  EXPECT_LT(a1, 1e-6 * w.bound());  // far below the bound itself
  // The central difference of f never exceeds Σ|A_j| + allowance (mean value of ω).
  const double T = 1e-3;
  double worst = 0.0;
  for (int k = 1; k < 5000; ++k) {
    const double t = k * T;
    worst = std::fmax(worst, std::abs((w.f(t + T) - w.f(t - T)) / (2.0 * T)));
  }
  EXPECT_LE(worst, w.bound() + a1);
}

TEST(ClaimJudgementTest, NoSampleOutsideZeta0StarIsVacuousNotHolds) {
  InnerReduce r;
  InnerLoopStats s;
  s.samples = 50;
  s.m1 = 1.0;
  s.m1_at.offer(1.0, SamplePoint{0.6, {0.01, 0.0, 0.0, 0.0}, 1.0}, 0);
  r.add(s);  // samples_outside_zeta0 = 0
  std::vector<ClaimEntry> out;
  thm2_claims(out, r, "ideal-inner-loop", "roll", AdrcAxisParams{}, LyapunovCheckOptions{}, 0.5);
  const ClaimEntry& c = find(out, "thm2.V3dot-negative-outside-zeta0");
  EXPECT_EQ(c.verdict, Verdict::kVacuous);
  EXPECT_FALSE(c.reason.empty());
}

TEST(ClaimJudgementTest, Theorem1ClaimsAreVacuousWithoutSamplesAndNotJudgedWhenNonFinite) {
  ErrorSystemStats st;
  st.samples = 10;  // all inside the origin radius
  std::vector<ClaimEntry> out;
  thm1_claims(out, st, "ideal-error-system", "x", 1, PositionAxisGains{}, 1e-3,
              LyapunovCheckOptions{}, false);
  EXPECT_EQ(find(out, "thm1.V1-positive-definite").verdict, Verdict::kVacuous);
  EXPECT_EQ(find(out, "thm1.V1dot-negative").verdict, Verdict::kVacuous);
  st.samples_away = 10;
  st.finite = false;  // e.g. V1 overflowed
  out.clear();
  thm1_claims(out, st, "ideal-error-system", "x", 1, PositionAxisGains{}, 1e-3,
              LyapunovCheckOptions{}, false);
  for (const auto& c : out) {
    EXPECT_EQ(c.verdict, Verdict::kNotJudged) << c.id;
    EXPECT_EQ(c.reason, kNonFiniteEvaluation) << c.id;
  }
  // A finite counterexample is still a violation.
  st.vdot_max.offer(0.5, SamplePoint{1.0, {1.0, 1.0, kNaN, kNaN}, 0.5}, 3);
  st.vdot_nonneg_norm.offer(1.0, SamplePoint{1.0, {1.0, 1.0, kNaN, kNaN}, 0.5}, 3);
  out.clear();
  thm1_claims(out, st, "ideal-error-system", "x", 1, PositionAxisGains{}, 1e-3,
              LyapunovCheckOptions{}, false);
  EXPECT_EQ(find(out, "thm1.V1dot-negative").verdict, Verdict::kViolated);
}

TEST(ClaimJudgementTest, GainClaimsCompareWithTheirStatedBounds) {
  EsoGains g;  // Table 2 roll: β2 = 2.9e4 < (3/4)·1400² = 1.47e6
  const ClaimEntry c = eso_condition_claim("roll", g);
  EXPECT_EQ(c.verdict, Verdict::kViolated);
  EXPECT_DOUBLE_EQ(c.threshold, 0.75 * 1400.0 * 1400.0);
  g.beta2 = 1.5e6;
  EXPECT_EQ(eso_condition_claim("roll", g).verdict, Verdict::kHolds);
  EXPECT_EQ(exact_b0_closed_claim("yaw", 1, 500.0, 3.5e-3).verdict, Verdict::kViolated);
  EXPECT_EQ(exact_b0_closed_claim("roll", 1, 500.0, 2.0e-3).verdict, Verdict::kHolds);
}

TEST(ClaimJudgementTest, ADivergedRunViolatesNoDivergenceWithItsCause) {
  std::vector<ClosedLoopRun> runs(2);
  EXPECT_EQ(no_divergence_claim(runs, 100, 10.0).verdict, Verdict::kHolds);
  runs[1].diverged = true;
  runs[1].diverged_at_s = 0.132;
  runs[1].cause = "observer-rate";
  runs[1].reason = "roll ESO z1 ...";
  const ClaimEntry c = no_divergence_claim(runs, 100, 10.0);
  EXPECT_EQ(c.verdict, Verdict::kViolated);
  EXPECT_EQ(*c.counterexample->trajectory, 101);
  EXPECT_EQ(c.values["diverged_cause"], "observer-rate");
}

}  // namespace
}  // namespace qc
