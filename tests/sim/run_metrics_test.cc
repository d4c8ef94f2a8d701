// SPDX-License-Identifier: MIT
#include "quadcert/sim/run_metrics.h"

#include <gtest/gtest.h>

#include <set>

namespace qc {
namespace {

TEST(RunMetricsTest, EachNameCarriesItsOwnFieldAndNamesAreUnique) {
  SimulationResult r;
  SimulationMetrics& m = r.metrics;
  m.position_error_at_3s_m = 1.0;
  m.max_position_error_after_3s_m = 2.0;
  m.max_xy_axis_error_after_3s_m = 3.0;
  m.rms_position_error_after_10s_m = 4.0;
  m.rms_accel_error_m_s2 = 5.0;
  m.max_tilt_deg = 6.0;
  m.max_target_tilt_deg = 7.0;
  m.min_vertical_accel_command_m_s2 = 8.0;
  m.rotor_saturation_fraction = 9.0;
  const auto metrics = run_metrics(r);
  ASSERT_EQ(metrics.size(), 9u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    EXPECT_TRUE(names.insert(metrics[i].first).second) << metrics[i].first;
    EXPECT_EQ(metrics[i].second, double(i + 1)) << metrics[i].first;  // summary.json's order
  }
  EXPECT_EQ(metrics[2].first, "max_xy_axis_error_after_3s_m");
  EXPECT_EQ(metrics[5].first, "max_tilt_deg");
}

}  // namespace
}  // namespace qc
