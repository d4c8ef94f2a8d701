// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/lyapunov_options.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(LyapunovOptionsTest, OneHorizonCapsTheSettleTimesAtHalfOfIt) {
  LyapunovCheckOptions o;
  o.set_horizon(0.6);
  EXPECT_EQ(o.error_horizon_s, 0.6);
  EXPECT_EQ(o.inner_horizon_s, 0.6);
  EXPECT_EQ(o.closed_horizon_s, 0.6);
  EXPECT_EQ(o.inner_settle_s, 0.3);   // default 0.5 capped at 0.6 / 2
  EXPECT_EQ(o.closed_settle_s, 0.3);  // default 1.0 capped
  EXPECT_NO_THROW(o.validate());
  LyapunovCheckOptions p;
  p.set_horizon(30.0);  // long horizons keep the defaults
  EXPECT_EQ(p.inner_settle_s, LyapunovCheckOptions{}.inner_settle_s);
  EXPECT_EQ(p.closed_settle_s, LyapunovCheckOptions{}.closed_settle_s);
  EXPECT_THROW(p.set_horizon(0.0), InvalidInput);
  EXPECT_THROW(p.set_horizon(std::nan("")), InvalidInput);
}

TEST(LyapunovOptionsTest, BoxSpecsParseAndMalformedOnesAreRejectedWithTheSpec) {
  LyapunovBoxes b;
  b.set_from_spec("error.e1=-0.5,0.25");
  EXPECT_EQ(b.error_e1.lo, -0.5);
  EXPECT_EQ(b.error_e1.hi, 0.25);
  b.set_from_spec("inner.b_scale=1e-1,2");
  EXPECT_EQ(b.inner_b_scale.lo, 0.1);
  for (const char* bad :
       {"error.e1", "error.e1=1", "error.e1=a,b", "error.e1=1,2x", "no.such=0,1"}) {
    try {
      b.set_from_spec(bad);
      ADD_FAILURE() << bad;
    } catch (const InvalidInput& e) {
      EXPECT_TRUE(contains(e.what(), "--box")) << e.what();
    }
  }
}

TEST(LyapunovOptionsTest, NonDefaultSpecsReadBackToTheSameBoxes) {
  LyapunovBoxes b;
  EXPECT_TRUE(b.non_default_specs().empty());
  b.error_e2 = {-0.1, 0.3};
  b.closed_rate = {0.0, 1e-7};
  const auto specs = b.non_default_specs();
  ASSERT_EQ(specs.size(), 2u);
  LyapunovBoxes c;
  for (const auto& s : specs) c.set_from_spec(s);
  EXPECT_EQ(c.error_e2.lo, -0.1);
  EXPECT_EQ(c.error_e2.hi, 0.3);
  EXPECT_EQ(c.closed_rate.hi, 1e-7);
}

TEST(LyapunovOptionsTest, ReplayCommandCarriesEverythingThatChangesATrajectory) {
  LyapunovCheckOptions o;
  o.samples = 8;
  o.seed = 42;
  o.set_horizon(2.0);
  o.zeta0 = 0.1;
  o.ideal_attitude_tolerance = 0.5;
  o.boxes.error_e1 = {-1.0, 1.0};
  const LyapunovInvocation inv{"my scenario.toml", {"attitude.roll.alpha1=20"}, "out dir"};
  const std::string cmd = lyapunov_replay_command(inv, o, 17);
  EXPECT_TRUE(contains(cmd, "--scenario 'my scenario.toml'")) << cmd;
  EXPECT_TRUE(contains(cmd, "--set attitude.roll.alpha1=20")) << cmd;
  EXPECT_TRUE(contains(cmd, "--box error.e1=-1,1")) << cmd;
  EXPECT_TRUE(contains(cmd, "--samples 8 ")) << cmd;
  EXPECT_TRUE(contains(cmd, "--seed 42 ")) << cmd;
  EXPECT_TRUE(contains(cmd, "--horizon 2 ")) << cmd;
  EXPECT_TRUE(contains(cmd, "--zeta0 0.1 ")) << cmd;
  EXPECT_TRUE(contains(cmd, "--ideal-attitude-tolerance 0.5 ")) << cmd;
  EXPECT_TRUE(contains(cmd, "--out 'out dir' --replay 17")) << cmd;
  // Defaults are not repeated.
  const std::string plain = lyapunov_replay_command({}, LyapunovCheckOptions{}, 3);
  EXPECT_FALSE(contains(plain, "--horizon")) << plain;
  EXPECT_FALSE(contains(plain, "--box")) << plain;
  EXPECT_FALSE(contains(plain, "--zeta0")) << plain;
}

/// The message of check(), which must throw InvalidInput.
template <class F>
std::string refusal(F check) {
  try {
    check();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InvalidInput";
  return "";
}

TEST(LyapunovOptionsTest, WorkBoundsNameTheSizeByTheCallersNames) {
  const LyapunovOptionNames names{
      {"samples", "S"}, {"closed_loop_samples", "C"}, {"horizon", "H"}, {"total", "S x H"}};
  EXPECT_NO_THROW(
      check_lyapunov_sample_counts(kLyapunovMaxSamples, kLyapunovMaxClosedLoopSamples, names));
  EXPECT_TRUE(contains(refusal([&] { check_lyapunov_sample_counts(100001, 1, names); }),
                       "S = 100001: must be at most 100000"));
  EXPECT_TRUE(contains(refusal([&] { check_lyapunov_sample_counts(1, 10001, names); }),
                       "C = 10001: must be at most 10000"));
  EXPECT_NO_THROW(check_lyapunov_horizon(kLyapunovMaxHorizonS, names));
  EXPECT_TRUE(contains(refusal([&] { check_lyapunov_horizon(1000.5, names); }),
                       "H = 1000.5: must be at most 1000 s"));
  LyapunovCheckOptions o;
  o.samples = 100000;
  o.set_horizon(1000.0);
  // (3 * 1e5 * 2000 + 4 * 1000) / 1e-3 = 6e11 steps.
  EXPECT_TRUE(contains(refusal([&] { check_lyapunov_total_work(o, 1e-3, names); }),
                       "S x H = 6e+11 steps: must be at most 1e+10 RK4 steps"));
  EXPECT_NO_THROW(check_lyapunov_total_work(o, 1.0, names));  // 6e8 steps with T = 1 s
  // A key the map does not hold is named by itself.
  EXPECT_TRUE(
      contains(refusal([] { check_lyapunov_sample_counts(100001, 1, {}); }), "samples = 100001"));
}

TEST(LyapunovOptionsTest, BadOptionsNameTheOption) {
  LyapunovCheckOptions o;
  o.ideal_attitude_tolerance = 0.0;
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(contains(e.what(), "--ideal-attitude-tolerance")) << e.what();
  }
  EXPECT_EQ(parse_trajectory_selection("closed-loop"), TrajectorySelection::kClosedLoop);
  EXPECT_THROW(parse_trajectory_selection("both"), InvalidInput);
}

}  // namespace
}  // namespace qc
