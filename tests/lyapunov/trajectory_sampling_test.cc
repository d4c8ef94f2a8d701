// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/trajectory_sampling.h"

#include <gtest/gtest.h>

#include "quadcert/core/error.h"

namespace qc {
namespace {

LyapunovCheckOptions six_and_two() {
  LyapunovCheckOptions o;
  o.samples = 6;
  o.closed_loop_samples = 2;
  return o;
}

TEST(TrajectorySamplingTest, IndicesAreLaidOutByKindAxisAndSample) {
  const LyapunovCheckOptions o = six_and_two();  // N = 6, C = 2: 38 trajectories
  EXPECT_EQ(total_trajectories(o), 38);
  EXPECT_EQ(locate_trajectory(o, 7).kind, TrajectoryRef::kErrorSystem);
  EXPECT_EQ(locate_trajectory(o, 7).axis, 1);
  EXPECT_EQ(locate_trajectory(o, 7).j, 1);
  EXPECT_EQ(locate_trajectory(o, 18).kind, TrajectoryRef::kInnerLoop);
  EXPECT_EQ(locate_trajectory(o, 18).axis, 0);
  EXPECT_EQ(locate_trajectory(o, 35).axis, 2);
  EXPECT_EQ(locate_trajectory(o, 37).kind, TrajectoryRef::kClosedLoop);
  EXPECT_EQ(locate_trajectory(o, 37).j, 1);
  EXPECT_THROW(locate_trajectory(o, 38), InvalidInput);
  EXPECT_THROW(locate_trajectory(o, -1), InvalidInput);
}

TEST(TrajectorySamplingTest, SetUpsArePureFunctionsOfTheIndexInsideTheirBoxes) {
  const ClosedLoopSetup s{};
  LyapunovCheckOptions o = six_and_two();
  o.boxes.error_e1 = {-0.5, 0.5};
  const ErrorSystemRun a = error_system_run(s, o, 1, 3);
  const ErrorSystemRun b = error_system_run(s, o, 1, 3);
  EXPECT_EQ(a.e1_0, b.e1_0);
  EXPECT_EQ(a.e2_0, b.e2_0);
  EXPECT_EQ(a.trajectory, 1 * 6 + 3);
  EXPECT_NE(error_system_run(s, o, 1, 4).e1_0, a.e1_0);
  EXPECT_GE(a.e1_0, -0.5);
  EXPECT_LE(a.e1_0, 0.5);
  const InnerLoopRun r = inner_loop_run(s, o, 2, 5);
  EXPECT_EQ(r.trajectory, 3 * 6 + 2 * 6 + 5);
  EXPECT_EQ(int(r.disturbance.amplitude.size()), o.omega_components);
  for (double amp : r.disturbance.amplitude) {
    EXPECT_GE(amp, o.boxes.inner_omega_amplitude.lo);
    EXPECT_LE(amp, o.boxes.inner_omega_amplitude.hi);
  }
}

TEST(TrajectorySamplingTest, TheFirstClosedLoopRunIsTheScenarioItself) {
  const ClosedLoopSetup s{};
  const LyapunovCheckOptions o = six_and_two();
  const ClosedLoopSetup c0 = closed_loop_setup(s, o, 0);
  EXPECT_EQ(c0.initial, s.initial);
  EXPECT_EQ(c0.disturbance.seed, s.disturbance.seed);
  EXPECT_EQ(c0.duration_s, o.closed_horizon_s);
  const ClosedLoopSetup c1 = closed_loop_setup(s, o, 1);
  EXPECT_FALSE(c1.initial == s.initial);
  EXPECT_LE(std::abs(c1.initial.position_m[0] - s.initial.position_m[0]),
            o.boxes.closed_position.hi);
}

}  // namespace
}  // namespace qc
