// SPDX-License-Identifier: MIT
#include "quadcert/scenario/disturbance_csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadcert/core/error.h"

namespace qc {
namespace {

TEST(DisturbanceCsvTest, WritingAndReadingIsExact) {
  DisturbanceSeries s;
  s.sample_period_s = 0.001;
  // Values with no short decimal form: the round trip must keep every bit.
  for (int k = 0; k < 50; ++k) {
    s.force_N.push_back({std::sin(k * 0.1), 1.0 / 3.0, -std::exp(-k)});
    s.torque_Nm.push_back({1e-300 * k, -0.0, std::sqrt(2.0) * k});
  }
  const DisturbanceSeries r = parse_disturbance_series_csv(disturbance_series_csv(s), 0.001, "t");
  ASSERT_EQ(r.force_N.size(), s.force_N.size());
  for (std::size_t k = 0; k < s.force_N.size(); ++k) {
    EXPECT_EQ(r.force_N[k], s.force_N[k]);
    EXPECT_EQ(r.torque_Nm[k], s.torque_Nm[k]);
  }
}

TEST(DisturbanceCsvTest, RejectsAnotherSamplePeriodAHeaderOrARowThatIsWrong) {
  DisturbanceSeries s;
  s.sample_period_s = 0.002;
  s.force_N.assign(3, {1.0, 0.0, 0.0});
  s.torque_Nm.assign(3, {});
  const std::string text = disturbance_series_csv(s);
  EXPECT_THROW(parse_disturbance_series_csv(text, 0.001, "t"), InvalidInput);  // t_s = 2 ms
  EXPECT_NO_THROW(parse_disturbance_series_csv(text, 0.002, "t"));
  EXPECT_THROW(parse_disturbance_series_csv("t_s,d\n0,1\n", 0.001, "t"), InvalidInput);
  const std::string h = std::string(kDisturbanceCsvHeader) + "\n";
  EXPECT_THROW(parse_disturbance_series_csv(h + "0,1,2,3,4,5\n", 0.001, "t"), InvalidInput);
  EXPECT_THROW(parse_disturbance_series_csv(h + "0,1,2,3,4,5,nan\n", 0.001, "t"), InvalidInput);
  EXPECT_THROW(parse_disturbance_series_csv(h + "0,1,2,3,4,5,6,7\n", 0.001, "t"), InvalidInput);
  EXPECT_THROW(load_disturbance_series_csv("/nonexistent/disturbance.csv", 0.001), InvalidInput);
}

}  // namespace
}  // namespace qc
