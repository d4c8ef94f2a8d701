// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/error_system_block.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace qc {
namespace {

const PositionAxisGains kTable1X{5.0, 0.5, 2.3, 7.5};

/// A block of trajectories from initial states across the saturated and linear regions.
std::array<ErrorSystemRun, kErrorSystemLanes> block_runs() {
  std::array<ErrorSystemRun, kErrorSystemLanes> runs;
  for (int i = 0; i < kErrorSystemLanes; ++i) {
    runs[i].gains = kTable1X;
    runs[i].e1_0 = -3.0 + 0.4 * i;
    runs[i].e2_0 = 2.0 - 0.25 * i;
    runs[i].horizon_s = 1.0;
    runs[i].trajectory = 100 + i;
  }
  return runs;
}

/// Equal, or both NaN (a tracker that took no sample reports NaN coordinates).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void expect_same_stats(const ErrorSystemStats& a, const ErrorSystemStats& b, int lane) {
  EXPECT_EQ(a.samples, b.samples) << lane;
  EXPECT_EQ(a.samples_away, b.samples_away) << lane;
  EXPECT_EQ(a.finite, b.finite) << lane;
  EXPECT_EQ(a.max_abs_closed, b.max_abs_closed) << lane;
  for (const auto& [x, y] :
       {std::pair{a.v_nonpositive, b.v_nonpositive}, std::pair{a.vdot_max, b.vdot_max},
        std::pair{a.vdot_nonneg_norm, b.vdot_nonneg_norm},
        std::pair{a.disagreement, b.disagreement}}) {
    EXPECT_EQ(x.key, y.key) << lane;
    EXPECT_EQ(x.trajectory, y.trajectory) << lane;
    EXPECT_TRUE(same(x.at.t_s, y.at.t_s)) << lane;
    EXPECT_TRUE(same(x.at.x[0], y.at.x[0])) << lane;
    EXPECT_TRUE(same(x.at.x[1], y.at.x[1])) << lane;
    EXPECT_TRUE(same(x.at.value, y.at.value)) << lane;
  }
}

// The AVX2 path (4 lanes per register) and the SSE2 path (2) run the same operations, each
// correctly rounded, so every finding and every heat-map point agrees bit for bit; and both
// agree with one trajectory run on its own (the lanes are independent).
TEST(ErrorSystemBlockTest, Avx2AndSse2PathsGiveTheSameBits) {
  if (!simd_avx2_available()) GTEST_SKIP() << "no AVX2 on this processor";
  const auto runs = block_runs();
  std::array<ErrorSystemStats, kErrorSystemLanes> sse2, avx2;
  std::vector<std::array<double, 3>> pts_sse2[kErrorSystemLanes], pts_avx2[kErrorSystemLanes];
  const V1Candidate cand{kTable1X};
  run_error_system_block(runs.data(), cand, sse2.data(), pts_sse2, 50, SimdPath::kSse2);
  run_error_system_block(runs.data(), cand, avx2.data(), pts_avx2, 50, SimdPath::kAvx2);
  for (int i = 0; i < kErrorSystemLanes; ++i) {
    expect_same_stats(sse2[i], avx2[i], i);
    expect_same_stats(sse2[i], run_error_system(runs[i], cand), i);
    ASSERT_EQ(pts_sse2[i].size(), pts_avx2[i].size());
    for (std::size_t k = 0; k < pts_sse2[i].size(); ++k) EXPECT_EQ(pts_sse2[i][k], pts_avx2[i][k]);
  }
  EXPECT_GT(sse2[0].samples_away, 0);  // the block did work
}

// kAuto picks a path the processor has; asking for AVX2 where it is missing is an error.
TEST(ErrorSystemBlockTest, AutoRunsAndMissingAvx2IsRefused) {
  const auto runs = block_runs();
  std::array<ErrorSystemStats, kErrorSystemLanes> a, s;
  const V1Candidate cand{kTable1X};
  run_error_system_block(runs.data(), cand, a.data(), nullptr, 100, SimdPath::kAuto);
  run_error_system_block(runs.data(), cand, s.data(), nullptr, 100, SimdPath::kSse2);
  for (int i = 0; i < kErrorSystemLanes; ++i) expect_same_stats(a[i], s[i], i);
  if (!simd_avx2_available()) {
    EXPECT_THROW(run_error_system_block(runs.data(), cand, a.data(), nullptr, 100, SimdPath::kAvx2),
                 std::invalid_argument);
  }
}

}  // namespace
}  // namespace qc
