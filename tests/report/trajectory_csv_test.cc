// SPDX-License-Identifier: MIT
#include "quadcert/report/trajectory_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "quadcert/model/plant.h"

namespace qc {
namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

SampleRecord record(double t) {
  SampleRecord r;
  r.t_s = t;
  for (int i = 0; i < kStateSize; ++i) r.state[i] = 0.1 * i + t;
  return r;
}

TEST(TrajectoryCsvTest, HeaderNamesEveryColumnOnceWithTheRequiredNames) {
  const std::string csv = trajectory_csv({});
  const auto lines = lines_of(csv);
  ASSERT_EQ(lines.size(), 1u);  // header only for an empty log
  const auto header = split(lines[0], ',');
  EXPECT_EQ(header, trajectory_csv_columns());
  EXPECT_EQ(std::set<std::string>(header.begin(), header.end()).size(), header.size());
  for (const char* name : {"t_s",
                           "x_m",
                           "y_m",
                           "z_m",
                           "vx_m_s",
                           "vy_m_s",
                           "vz_m_s",
                           "roll_rad",
                           "pitch_rad",
                           "yaw_rad",
                           "roll_rate_rad_s",
                           "pitch_rate_rad_s",
                           "yaw_rate_rad_s",
                           "x_ref_m",
                           "y_ref_m",
                           "z_ref_m",
                           "vx_ref_m_s",
                           "tau1_m_s2",
                           "tau2_m_s2",
                           "tau3_m_s2",
                           "thrust_cmd_N",
                           "thrust_applied_N",
                           "roll_target_rad",
                           "pitch_target_rad",
                           "yaw_target_rad",
                           "roll_rate_ref_rad_s",
                           "roll_z1",
                           "roll_z2",
                           "roll_f_true",
                           "roll_torque_cmd_Nm",
                           "roll_torque_applied_Nm",
                           "pitch_z2",
                           "yaw_f_true",
                           "yaw_torque_applied_Nm",
                           "rotor1_rad_s",
                           "rotor4_rad_s",
                           "saturated",
                           "ext_fx_N",
                           "ext_yaw_torque_Nm",
                           "roll_meas_rad",
                           "yaw_rate_meas_rad_s"}) {
    EXPECT_NO_THROW(trajectory_csv_column(name)) << name;
  }
}

TEST(TrajectoryCsvTest, OneRowPerRecordWithEveryColumn) {
  const std::vector<SampleRecord> log = {record(0.0), record(0.01), record(0.02)};
  const auto lines = lines_of(trajectory_csv(log));
  ASSERT_EQ(lines.size(), log.size() + 1);
  const std::size_t n = trajectory_csv_columns().size();
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split(lines[i], ',').size(), n);
}

TEST(TrajectoryCsvTest, NanIsWrittenAsNanAndInfinityAsInf) {
  SampleRecord r = record(1.0);
  r.z1[0] = std::numeric_limits<double>::quiet_NaN();
  r.z2[2] = -std::numeric_limits<double>::infinity();
  const auto row = split(lines_of(trajectory_csv({r}))[1], ',');
  EXPECT_EQ(row[trajectory_csv_column("roll_z1") - 1], "nan");
  EXPECT_EQ(row[trajectory_csv_column("yaw_z2") - 1], "-inf");
}

TEST(TrajectoryCsvTest, ValuesReadBackToTenSignificantDigits) {
  SampleRecord r = record(0.0);
  r.state[kX] = 1.234567890123;
  r.torque_cmd_Nm[1] = -3.3e-7;
  r.saturated = true;
  const auto row = split(lines_of(trajectory_csv({r}))[1], ',');
  // %.10g keeps 10 significant digits: relative error at most 0.5e-9.
  EXPECT_NEAR(std::stod(row[trajectory_csv_column("x_m") - 1]), 1.234567890123,
              1.234567890123 * 5e-10);
  EXPECT_DOUBLE_EQ(std::stod(row[trajectory_csv_column("pitch_torque_cmd_Nm") - 1]), -3.3e-7);
  EXPECT_EQ(row[trajectory_csv_column("saturated") - 1], "1");
}

TEST(TrajectoryCsvTest, ErrorColumnsArePositionMinusReference) {
  SampleRecord r;
  r.state[kX] = 4.0;
  r.state[kY] = 1.0;
  r.state[kZ] = 5.0;
  r.ref_position_m = {1.0, 5.0, 5.0};  // errors (3, -4, 0): Euclidean norm 5
  const auto row = split(lines_of(trajectory_csv({r}))[1], ',');
  EXPECT_EQ(row[trajectory_csv_column("x_err_m") - 1], "3");
  EXPECT_EQ(row[trajectory_csv_column("y_err_m") - 1], "-4");
  EXPECT_EQ(row[trajectory_csv_column("position_error_m") - 1], "5");
}

TEST(TrajectoryCsvTest, ColumnIndexIsOneBasedAndUnknownNamesThrow) {
  EXPECT_EQ(trajectory_csv_column("t_s"), 1);
  EXPECT_EQ(trajectory_csv_column("x_m"), 2);
  EXPECT_THROW(trajectory_csv_column("no_such_column"), std::out_of_range);
}

}  // namespace
}  // namespace qc
