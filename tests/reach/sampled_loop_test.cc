// SPDX-License-Identifier: MIT
#include "quadcert/reach/sampled_loop.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "quadcert/core/error.h"
#include "quadcert/sim/closed_loop_stepper.h"

namespace qc {
namespace {

using L = SampledLoopState;

/// paper-sim from a box of `scale` times the issue's (±0.05 m, ±0.05 m/s, ±1°, ±0.05 rad/s)
/// about its start, with |F_i| <= force_N, over `horizon_s`.
SampledLoopReachOptions small_box(double scale, double force_N, double horizon_s) {
  SampledLoopReachOptions o;
  for (int i = 0; i < 3; ++i) {
    o.position_half_width_m[i] *= scale;
    o.velocity_half_width_m_s[i] *= scale;
    o.angle_half_width_rad[i] *= scale;
    o.rate_half_width_rad_s[i] *= scale;
    o.force_bound_N[i] = force_N;
  }
  o.horizon_s = horizon_s;
  return o;
}

/// The enclosure is of the loop in real arithmetic; the double simulator rounds, most in the
/// allocation's round trip (w_i ~ 1e6 rad²/s² mixed back to a yaw torque of k_m·Σ±w_i loses
/// about 4u·k_m·Σw_i = 1e-17 N·m, 3e-15 rad/s² in the yaw disturbance f). Simulated values
/// may lie this far outside (measured: 3.8e-16 in e2 of yaw at t = 0).
constexpr double kSimulatorRounding = 1e-12;

/// How many samples of simulations from the box (corners and interior points, each with a
/// constant force of a corner of ±force_N) lie outside the enclosure: every plant state, the
/// ESO state z[k] the command used, and the observables ζ, e1, e2 at every sample. The
/// simulator is the project's (sim/closed_loop_stepper.h) with RK4 at T/10, whose truncation
/// error (about 1e-15 here) is far below the enclosures' widths.
int samples_outside(const SampledLoopReachOptions& o, const SampledLoopReach& r, double force_N,
                    int runs, std::uint64_t seed, std::string* first) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  int outside = 0;
  for (int run = 0; run < runs; ++run) {
    ClosedLoopSetup setup = o.setup;
    setup.integrator.substeps = 10;
    const bool corner = run % 2 == 0;
    const auto pick = [&](double half) {
      return corner ? (coin(rng) ? half : -half) : half * unit(rng);
    };
    for (int i = 0; i < 3; ++i) {
      setup.initial.position_m[i] += pick(o.position_half_width_m[i]);
      setup.initial.velocity_m_s[i] += pick(o.velocity_half_width_m_s[i]);
      setup.initial.angle_rad[i] += pick(o.angle_half_width_rad[i]);
      setup.initial.rate_rad_s[i] += pick(o.rate_half_width_rad_s[i]);
      setup.disturbance.force.constant_N[i] = coin(rng) ? force_N : -force_N;
    }
    ClosedLoopStepper loop(setup);
    for (const SampledLoopSample& s : r.samples) {
      const ClosedLoopSample& q = loop.step();
      const auto check = [&](const Interval& box, double v, const std::string& what) {
        if (!(box.lo() - kSimulatorRounding <= v && v <= box.hi() + kSimulatorRounding)) {
          if (outside++ == 0 && first) {
            char buf[200];
            std::snprintf(buf, sizeof buf, " at t = %.4f: %.17g not in [%.17g, %.17g]", s.t_s, v,
                          box.lo(), box.hi());
            *first = what + buf;
          }
        }
      };
      for (int j = 0; j < kStateSize; ++j) check(s.state[L::kPlant + j], q.state[j], L::name(j));
      for (int i = 0; i < 3; ++i) {
        const AxisCommand& c = q.command.axis[i];
        check(s.state[L::z1(i)], c.z1, L::name(L::z1(i)));
        check(s.state[L::z2(i)], c.z2, L::name(L::z2(i)));
        check(s.outputs[kLoopZetaRoll + i], c.rate_ref_rad_s - c.z1, "zeta");
        check(s.outputs[kLoopE1Roll + i], c.z1 - q.state[kPhiDot + i], "e1");
        check(s.outputs[kLoopE2Roll + i], c.z2 - q.f_true[i], "e2 " + std::string(axis_name(i)));
        check(s.outputs[kLoopErrorX + i], q.state[kX + i] - q.reference.position_m[i],
              "position error");
      }
      for (int j = 0; j < 4; ++j) {
        check(s.outputs[kLoopRotor1 + j], q.allocation.speed_rad_s[j], "rotor speed");
      }
      check(s.outputs[kLoopThrust], q.allocation.applied.thrust_N, "thrust");
    }
  }
  return outside;
}

// Soundness: from a box of 1/1000 of the issue's about paper-sim's start, with |F| <= 1e-4 N,
// the enclosure of 100 samples contains 40 simulations (corners and interior points, with
// constant forces at the bound) at every sample, in every state and observable.
TEST(SampledLoopReachTest, SimulationsFromTheBoxLieInTheEnclosureAtEverySample) {
  const SampledLoopReachOptions o = small_box(1e-3, 1e-4, 0.1);
  const SampledLoopReach r = reach_sampled_loop(o);
  ASSERT_TRUE(r.complete) << r.stopped_because;
  ASSERT_EQ(r.samples.size(), 100u);
  std::string first;
  EXPECT_EQ(samples_outside(o, r, 1e-4, 40, 3, &first), 0) << first;
  // The enclosure is not vacuous: the roll rate's band stays within 20x the initial box's.
  EXPECT_LT(r.samples.back().state[L::kPlant + kPhiDot].width(),
            20.0 * 2.0 * o.rate_half_width_rad_s[0]);
}

// The disturbance is what makes disturbed simulations fit: with the force bound dropped from the
// analysis, simulations under |F| = 0.01 N leave the enclosure; with it, they stay inside.
TEST(SampledLoopReachTest, DroppingTheForceBoundLetsDisturbedSimulationsEscape) {
  SampledLoopReachOptions o = small_box(1e-3, 0.0, 0.03);
  const SampledLoopReach without = reach_sampled_loop(o);
  ASSERT_TRUE(without.complete) << without.stopped_because;
  EXPECT_GT(samples_outside(o, without, 0.01, 8, 5, nullptr), 0);
  o.force_bound_N = {0.01, 0.01, 0.01};
  const SampledLoopReach with = reach_sampled_loop(o);
  ASSERT_TRUE(with.complete) << with.stopped_because;
  std::string first;
  EXPECT_EQ(samples_outside(o, with, 0.01, 8, 5, &first), 0) << first;
}

// From a single initial state without disturbance the enclosure is the simulation's up to the
// flow's Taylor remainder and rounding: the position band after 50 samples is below 1e-9 m.
TEST(SampledLoopReachTest, PointInitialSetGivesANarrowBandAroundTheSimulation) {
  const SampledLoopReachOptions o = small_box(0.0, 0.0, 0.05);
  const SampledLoopReach r = reach_sampled_loop(o);
  ASSERT_TRUE(r.complete) << r.stopped_because;
  std::string first;
  EXPECT_EQ(samples_outside(o, r, 0.0, 1, 1, &first), 0) << first;
  for (int j = 0; j < 3; ++j) EXPECT_LT(r.samples.back().state[L::kPlant + kX + j].width(), 1e-9);
  EXPECT_LT(r.samples.back().state[L::kPlant + kPhiDot].width(), 1e-6);
}

// The enclosure grows with the initial box: what limits the method (header comment). From the
// issue's full box the first-order enclosure stops within its first samples, with the reason.
TEST(SampledLoopReachTest, IssueSizedBoxStopsEarlyWithTheReason) {
  const SampledLoopReachOptions o = small_box(1.0, 0.1, 0.1);
  const SampledLoopReach r = reach_sampled_loop(o);
  EXPECT_FALSE(r.complete);
  EXPECT_FALSE(r.stopped_because.empty());
  EXPECT_LT(r.samples.size(), 100u);
}

TEST(SampledLoopReachTest, BadOptionsNameTheKeyAndPidIsRejected) {
  SampledLoopReachOptions o;
  o.velocity_half_width_m_s[1] = -1.0;
  try {
    reach_sampled_loop(o);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_half_width_m_s[1]"), std::string::npos);
  }
  o = SampledLoopReachOptions{};
  o.setup.controller = AttitudeControllerKind::kPid;
  EXPECT_THROW(reach_sampled_loop(o), InvalidInput);
  o = SampledLoopReachOptions{};
  o.horizon_s = 0.0;
  EXPECT_THROW(reach_sampled_loop(o), InvalidInput);
}

TEST(SampledLoopReachTest, StateAndOutputNamesAreDistinct) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < L::kSize; ++i) names.insert(L::name(i));
  EXPECT_EQ(names.size(), L::kSize);
  std::set<std::string> outputs;
  for (int i = 0; i < kLoopMapOutputs; ++i) outputs.insert(sampled_loop_output_name(i));
  EXPECT_EQ(outputs.size(), std::size_t(kLoopMapOutputs));
  EXPECT_THROW(L::name(L::kSize), InvalidInput);
}

}  // namespace
}  // namespace qc
