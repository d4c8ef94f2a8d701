// SPDX-License-Identifier: MIT
#include "quadcert/reach/arch_quad.h"

#include <gtest/gtest.h>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <cmath>
#include <random>

#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"

namespace qc {
namespace {

using State = std::array<double, 12>;

#ifdef QUADCERT_SANITIZED
constexpr int kSimulations = 20;  // sanitised builds run ~10x slower
#else
constexpr int kSimulations = 200;
#endif

std::array<Interval, 12> box_of(double delta) {
  std::array<Interval, 12> b;
  for (int i = 0; i < 12; ++i) b[i] = i < 6 ? Interval(-delta, delta) : Interval(0.0);
  return b;
}

// The constants the ARCH sources give (proofs/arch_quad.md): m = 1.4, Jx = Jy = 0.054,
// Jz = 0.104; and at hover (x = 0 but x3 = 1, the setpoint) the field is 0.
TEST(ArchQuadTest, ConstantsAndHoverEquilibrium) {
  const ArchQuadParams p;
  EXPECT_NEAR(p.mass_kg(), 1.4, 1e-15);
  EXPECT_NEAR(p.jx(), 0.054, 1e-15);
  EXPECT_NEAR(p.jz(), 0.104, 1e-15);
  State x{};
  x[2] = 1.0;
  const State d = ArchQuadField{p}(x);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(d[i], 0.0, 1e-12) << i;
}

// Soundness: RK4 simulations (step 1e-4 s, error far below the tolerance) from the corners
// and random points of the Δ = 0.1 box lie, at every step's end, in that step's enclosure
// of all 12 states, and within its box over the step.
TEST(ArchQuadTest, SimulationsFromTheBoxLieInTheFlowpipe) {
  FlowpipeOptions o;
  o.horizon_s = 2.0;
  const ArchQuadField f{};
  const Flowpipe<12> fp = compute_flowpipe<12, 4>(f, Zonotope<12>::of_box(box_of(0.1)), o);
  ASSERT_TRUE(fp.complete) << fp.stopped_because;
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<State> rk4;
  const auto rhs = [&f](const State& x, State& dx, double) { dx = f(x); };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const double tol = 1e-9;
  for (int q = 0; q < 64 + kSimulations; ++q) {
    State x{};
    for (int i = 0; i < 6; ++i) x[i] = q < 64 ? (((q >> i) & 1) ? 0.1 : -0.1) : u(rng);
    double t = 0.0;
    for (const auto& s : fp.steps) {
      for (int sub = 0; sub < 100; ++sub) {
        rk4.do_step(rhs, x, t, 1e-4);
        t += 1e-4;
        for (int i = 0; i < 12; ++i) {
          ASSERT_TRUE(x[i] >= s.over_step[i].lo() - tol && x[i] <= s.over_step[i].hi() + tol)
              << "state " << i << " at t = " << t << ", start " << q;
        }
      }
      for (int i = 0; i < 12; ++i) {
        ASSERT_TRUE(x[i] >= s.at_end[i].lo() - tol && x[i] <= s.at_end[i].hi() + tol)
            << "state " << i << " at t = " << s.t1 << ", start " << q;
      }
    }
  }
}

// Δ = 0.1: every requirement certified in one piece, the certified slack never above the
// simulated one, and the enclosure of the height at 5 s around every simulation's.
TEST(ArchQuadTest, DeltaPointOneIsCertified) {
  ArchQuadReachOptions o;
  o.delta = 0.1;
  o.simulations = kSimulations;
  const ArchQuadReachResult r = reach_arch_quad(o);
  ASSERT_EQ(r.verdict, Verdict::kCertified) << r.undecided_because;
  ASSERT_EQ(r.requirements.size(), 3u);
  for (const auto& q : r.requirements) {
    EXPECT_EQ(q.verdict, Verdict::kCertified) << q.name;
    EXPECT_GT(q.margin, 0.0) << q.name;
    EXPECT_LE(q.margin, q.simulated_margin) << q.name;
  }
  for (int i = 0; i < 12; ++i) {
    EXPECT_LE(r.final_states[i].lo(), r.sim_final_lo[i]) << i;
    EXPECT_GE(r.final_states[i].hi(), r.sim_final_hi[i]) << i;
    for (std::size_t k = 0; k < r.t0_s.size(); ++k) {
      ASSERT_LE(r.states_over_step[k][i].lo(), r.sim_lo[k][i]) << k << " " << i;
      ASSERT_GE(r.states_over_step[k][i].hi(), r.sim_hi[k][i]) << k << " " << i;
    }
  }
}

#ifndef QUADCERT_SANITIZED
// Δ = 0.4 (the benchmark's specified case) certified; Δ = 0.8 falsified: a corner overshoots
// 1.4 m, and the flowpipe from that one initial state proves it (validated witness).
TEST(ArchQuadTest, DeltaPointFourCertifiedAndPointEightFalsified) {
  ArchQuadReachOptions o;
  o.delta = 0.4;
  o.simulations = kSimulations;
  const ArchQuadReachResult r = reach_arch_quad(o);
  EXPECT_EQ(r.verdict, Verdict::kCertified) << r.undecided_because;
  o.delta = 0.8;
  const ArchQuadReachResult f = reach_arch_quad(o);
  ASSERT_EQ(f.verdict, Verdict::kFalsified);
  const RequirementVerdict& ceiling = f.requirements[0];
  EXPECT_EQ(ceiling.verdict, Verdict::kFalsified);
  EXPECT_LT(ceiling.margin, 0.0);
  EXPECT_TRUE(ceiling.witness_validated);
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::fabs(ceiling.witness_x0[i]), 0.8);
  // The witness replayed: its simulation exceeds 1.4 m.
  const ArchQuadField field{};
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta4<State> rk4;
  State x = ceiling.witness_x0;
  double top = x[2];
  for (int k = 0; k < 30000; ++k) {
    rk4.do_step([&](const State& s, State& d, double) { d = field(s); }, x, k * 1e-4, 1e-4);
    top = std::max(top, x[2]);
  }
  EXPECT_GT(top, 1.4);
}
#endif

// A specification of one's own: the vertical speed w = x6 within ±0.1 m/s from 3 s on is
// falsified at Δ = 0.4 with a validated witness, while |w| < 3 m/s over the whole run is
// certified (the simulations reach 2.27 m/s).
TEST(ArchQuadTest, UserRequirementsOnOtherStatesAreDecided) {
  ArchQuadReachOptions o;
  o.delta = 0.4;
  o.simulations = kSimulations;
  ReachRequirement settled, bounded;
  settled.name = "settled";
  settled.output = 5;
  settled.above = -0.1;
  settled.below = 0.1;
  settled.from_s = 3.0;
  bounded.name = "bounded";
  bounded.output = *arch_quad_state_index("w");
  bounded.above = -3.0;
  bounded.below = 3.0;
  o.requirements = {settled, bounded};
  const ArchQuadReachResult r = reach_arch_quad(o);
  ASSERT_EQ(r.requirements.size(), 2u);
  EXPECT_EQ(r.requirements[0].verdict, Verdict::kFalsified);
  EXPECT_TRUE(r.requirements[0].witness_validated);
  EXPECT_GE(r.requirements[0].witness_time_s, 3.0);
  EXPECT_EQ(r.requirements[1].verdict, Verdict::kCertified) << r.undecided_because;
  EXPECT_EQ(r.verdict, Verdict::kFalsified);
  EXPECT_EQ(r.requirements[1].text, "x6 in (-3, 3) m/s on [0, end] s");
}

TEST(ArchQuadTest, RequirementTextAndStateNames) {
  const auto spec = arch_quad_specification();
  ASSERT_EQ(spec.size(), 3u);
  EXPECT_EQ(spec[0].text(), "x3 < 1.4 m on [0, 5] s");
  EXPECT_EQ(spec[1].text(), "x3 > 0.9 m on [1, 5] s");
  EXPECT_EQ(spec[2].text(), "x3 in (0.98, 1.02) m at 5 s");
  EXPECT_EQ(arch_quad_state_index("height"), std::optional<std::size_t>(2));
  EXPECT_EQ(arch_quad_state_index("x12"), std::optional<std::size_t>(11));
  EXPECT_FALSE(arch_quad_state_index("altitude"));
}

TEST(ArchQuadTest, BadOptionsNameTheKey) {
  ArchQuadReachOptions o;
  o.delta = -1.0;
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("reach.delta"), std::string::npos) << e.what();
  }
  o = ArchQuadReachOptions{};
  o.simulation_step_s = 1.0;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = ArchQuadReachOptions{};
  o.requirements[2].at_s = 4.995;  // not the end of a 0.01 s step
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("requirement[2].at_s = 4.995", 0), 0u) << e.what();
  }
  o = ArchQuadReachOptions{};
  o.requirements[0].above = 2.0;  // above >= below
  EXPECT_THROW(o.validate(), InvalidInput);
  o.requirements.clear();
  EXPECT_THROW(o.validate(), InvalidInput);
}

// An interrupt stops the run with nothing certified.
TEST(ArchQuadTest, InterruptLeavesItUndecided) {
  set_interrupt_for_testing(2);
  ArchQuadReachOptions o;
  o.delta = 0.1;
  o.simulations = 1;
  const ArchQuadReachResult r = reach_arch_quad(o);
  set_interrupt_for_testing(0);
  EXPECT_EQ(r.verdict, Verdict::kUndecided);
  EXPECT_EQ(r.undecided_because, "interrupted");
}

}  // namespace
}  // namespace qc
