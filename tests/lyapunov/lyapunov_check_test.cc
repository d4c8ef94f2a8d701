// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/lyapunov_check.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "../support/cli_run.h"
#include "quadcert/core/error.h"

namespace qc {
namespace {

LyapunovCheckOptions small_options() {
  LyapunovCheckOptions o;
  o.samples = 6;
  o.closed_loop_samples = 2;
  o.error_horizon_s = 3.0;
  o.inner_horizon_s = 2.0;
  o.closed_horizon_s = 2.0;
  o.inner_settle_s = 0.5;
  o.closed_settle_s = 0.5;
  o.certify_invariant = false;  // its own test below (a few seconds per run)
  return o;
}

const ClaimEntry& find(const LyapunovCheckResult& r, const std::string& id,
                       const std::string& system, const std::string& axis) {
  for (const auto& c : r.claims) {
    if (c.id == id && c.system == system && c.axis == axis) return c;
  }
  throw std::runtime_error("claim not found: " + id + " " + system + " " + axis);
}

TEST(LyapunovCheckTest, Theorem1HoldsOnIdealErrorSystem) {
  LyapunovCheckOptions o = small_options();
  o.selection = TrajectorySelection::kIdeal;
  const auto r = run_lyapunov_check(ClosedLoopSetup{}, o);
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_EQ(find(r, "thm1.V1-positive-definite", "ideal-error-system", axis).verdict,
              Verdict::kHolds);
    EXPECT_EQ(find(r, "thm1.V1dot-negative", "ideal-error-system", axis).verdict, Verdict::kHolds);
    EXPECT_EQ(
        find(r, "thm1.V1dot-closed-form-matches-differenced", "ideal-error-system", axis).verdict,
        Verdict::kHolds);
  }
}

TEST(LyapunovCheckTest, PerturbedErrorSystemIsReportedViolatedWithTrueCounterexample) {
  LyapunovCheckOptions o = small_options();
  o.selection = TrajectorySelection::kIdeal;
  o.accel_perturbation = 2.0;
  o.error_horizon_s = 10.0;
  const ClosedLoopSetup s{};
  const auto r = run_lyapunov_check(s, o);
  const auto& c = find(r, "thm1.V1dot-negative", "ideal-error-system", "x");
  ASSERT_EQ(c.verdict, Verdict::kViolated);
  ASSERT_TRUE(c.counterexample.has_value());
  const double e1 = c.counterexample->state[0].second, e2 = c.counterexample->state[1].second;
  const auto& g = s.position.axis[0];
  EXPECT_GT(position_v1_dot_along(g, e1, e2, position_error_accel(g, e1, e2) + 2.0), 0.0);
  // The replayed trajectory passes through the counterexample's state at its time.
  const std::string csv = replay_trajectory_csv(s, o, *c.counterexample->trajectory);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  bool found = false;
  while (std::getline(in, line)) {
    double t = 0, a = 0, b = 0;
    char comma = 0;
    std::istringstream ls(line);
    ls >> t >> comma >> a >> comma >> b;
    if (std::abs(t - c.counterexample->t_s) < 1e-9) {
      EXPECT_NEAR(a, e1, 1e-9 * (1 + std::abs(e1)));
      EXPECT_NEAR(b, e2, 1e-9 * (1 + std::abs(e2)));
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(LyapunovCheckTest, TinyAlpha1ViolatesCondition23) {
  LyapunovCheckOptions o = small_options();
  o.selection = TrajectorySelection::kIdeal;
  ClosedLoopSetup s{};
  s.adrc[kRoll].nlsef.alpha1 = 0.5;
  const auto r = run_lyapunov_check(s, o);
  const auto& c = find(r, "thm2.condition-23", "ideal-inner-loop", "roll");
  EXPECT_EQ(c.verdict, Verdict::kViolated);
  EXPECT_GT(c.values["alpha1_min_condition_23"].get<double>(), 0.5);
}

TEST(LyapunovCheckTest, LargeOmegaViolatesCondition23) {
  // With ω amplitude up to 1e5 rad/s³ the ESO lags f by e2 ~ ω/β2-ish, and M1 grows past what
  // α1 = 15 can dominate for ζ0 = 0.05 rad/s (α1 > M1/fal(0.05) = M1/0.2236 needs M1 < 3.4).
  LyapunovCheckOptions o = small_options();
  o.selection = TrajectorySelection::kIdeal;
  o.boxes.inner_omega_amplitude = {1e5, 1e5};
  o.boxes.inner_v_amplitude = {0.0, 0.0};
  const auto r = run_lyapunov_check(ClosedLoopSetup{}, o);
  EXPECT_EQ(find(r, "thm2.condition-23", "ideal-inner-loop", "roll").verdict, Verdict::kViolated);
}

TEST(LyapunovCheckTest, EsoConditionIsJudgedOnTheGains) {
  // Table 2 roll: β2 = 2.9e4 against (3/4)·1400² = 1.47e6: violated (a finding).
  LyapunovCheckOptions o = small_options();
  o.selection = TrajectorySelection::kIdeal;
  ClosedLoopSetup s{};
  s.adrc[kPitch].eso.beta2 = 0.75 * 1.4e3 * 1.4e3 * 1.01;
  const auto r = run_lyapunov_check(s, o);
  EXPECT_EQ(find(r, "eso.condition", "gains", "roll").verdict, Verdict::kViolated);
  EXPECT_EQ(find(r, "eso.condition", "gains", "pitch").verdict, Verdict::kHolds);
}

// Everything a claim reports except timing, as text (the thread count must not change it).
std::string claims_text(const LyapunovCheckResult& r) {
  std::ostringstream os;
  os.precision(17);
  for (const auto& c : r.claims) {
    os << c.id << ' ' << c.system << ' ' << c.axis << ' ' << to_string(c.verdict) << ' ' << c.value
       << ' ' << c.threshold << ' ' << c.margin << ' ' << c.reason << ' ' << c.samples << ' '
       << c.values.dump();
    if (c.counterexample) {
      os << ' ' << c.counterexample->trajectory.value_or(-1) << ' ' << c.counterexample->t_s << ' '
         << c.counterexample->value;
    }
    os << '\n';
  }
  return os.str();
}

TEST(LyapunovCheckTest, ResultsDoNotDependOnThreadCount) {
  LyapunovCheckOptions o = small_options();
  o.threads = 1;
  const auto a = run_lyapunov_check(ClosedLoopSetup{}, o);
  o.threads = 3;
  const auto b = run_lyapunov_check(ClosedLoopSetup{}, o);
  EXPECT_EQ(claims_text(a), claims_text(b));
  EXPECT_EQ(a.heat_points, b.heat_points);
}

TEST(LyapunovCheckTest, BadOptionsAreRejected) {
  LyapunovCheckOptions o = small_options();
  o.samples = 0;
  EXPECT_THROW(run_lyapunov_check(ClosedLoopSetup{}, o), InvalidInput);
  o = small_options();
  o.boxes.error_e1 = {1.0, -1.0};
  EXPECT_THROW(run_lyapunov_check(ClosedLoopSetup{}, o), InvalidInput);
  o = small_options();
  o.error_horizon_s = std::nan("");
  EXPECT_THROW(run_lyapunov_check(ClosedLoopSetup{}, o), InvalidInput);
  EXPECT_THROW(o.boxes.set("no.such.box", 0, 1), InvalidInput);
  EXPECT_THROW(locate_trajectory(small_options(), 6 * 6 + 2), InvalidInput);
}

TEST(LyapunovCheckTest, TrajectoryIndicesAreLaidOutByKind) {
  const LyapunovCheckOptions o = small_options();  // N = 6, C = 2
  EXPECT_EQ(locate_trajectory(o, 7).kind, TrajectoryRef::kErrorSystem);
  EXPECT_EQ(locate_trajectory(o, 7).axis, 1);
  EXPECT_EQ(locate_trajectory(o, 7).j, 1);
  EXPECT_EQ(locate_trajectory(o, 18).kind, TrajectoryRef::kInnerLoop);
  EXPECT_EQ(locate_trajectory(o, 37).kind, TrajectoryRef::kClosedLoop);
  EXPECT_EQ(locate_trajectory(o, 37).j, 1);
}

TEST(LyapunovCheckCliTest, BadInputExitsWithStatus2AndWritesNothing) {
  const test::TempDir tmp("qc_lyapunov_");
  const std::filesystem::path out = tmp.path() / "out";
  for (const std::string args :
       {"--samples 0", "--box error.e1=1,-1", "--horizon nan", "--sampler sobol"}) {
    EXPECT_EQ(test::run_quadcert(tmp.path(), "lyapunov-check --out out " + args, "/dev/null",
                                 "/dev/null"),
              2)
        << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

TEST(LyapunovCheckCliTest, ReplayWritesTheTrajectoryCsv) {
  const test::TempDir tmp("qc_lyapunov_");
  EXPECT_EQ(
      test::run_quadcert(tmp.path(), "lyapunov-check --samples 4 --horizon 1 --out out --replay 5",
                         "/dev/null", "/dev/null"),
      0);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out/replay-5.csv"));
}

}  // namespace
}  // namespace qc

namespace qc {
namespace {

// thm2.sampled-loop-bound: with Table 2 at T = 1 ms and the default boxes (|ω| <= 3·100,
// |v'| <= 1·2π·2) every attitude axis is certified, the certified |e1| bound is at least the
// steady error of a constant ω = W, W·sqrt(δ1)/β2 (the ESO's fixed point in fal's linear
// branch), and at least what the sampled trajectories reached after the settle time; at
// T = 2 ms the loop is refuted (falsified) on every axis.
TEST(LyapunovCheckTest, SampledLoopBoundIsCertifiedAt1msAndRefutedAt2ms) {
  LyapunovCheckOptions o = small_options();
  o.certify_invariant = true;
  o.selection = TrajectorySelection::kIdeal;
  const ClosedLoopSetup s{};
  const auto r = run_lyapunov_check(s, o);
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    const ClaimEntry& c = find(r, "thm2.sampled-loop-bound", "ideal-inner-loop", axis);
    ASSERT_EQ(c.verdict, Verdict::kCertified) << axis << ": " << c.note;
    const int a = std::string(axis) == "roll" ? 0 : (std::string(axis) == "pitch" ? 1 : 2);
    const EsoGains& g = s.adrc[a].eso;
    const double steady_e1 = 300.0 * std::sqrt(g.delta1) / g.beta2;
    const auto& cert = c.values["certified_ultimate_bounds"];
    EXPECT_GE(cert["e1_rad_s"].get<double>(), steady_e1 * (1.0 - 1e-9)) << axis;
    EXPECT_LE(cert["e1_rad_s"].get<double>(), 1.5 * steady_e1) << axis;
    EXPECT_GE(cert["zeta_rad_s"].get<double>(),
              c.values["largest_after_settle"]["zeta_rad_s"].get<double>())
        << axis;
    EXPECT_GE(cert["e2_rad_s2"].get<double>(),
              c.values["largest_after_settle"]["e2_rad_s2"].get<double>())
        << axis;
  }
  ClosedLoopSetup slow{};
  slow.sample_period_s = 2e-3;
  const auto r2 = run_lyapunov_check(slow, o);
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    EXPECT_EQ(find(r2, "thm2.sampled-loop-bound", "ideal-inner-loop", axis).verdict,
              Verdict::kFalsified)
        << axis;
  }
}

}  // namespace
}  // namespace qc
