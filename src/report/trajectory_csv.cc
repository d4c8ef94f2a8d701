// SPDX-License-Identifier: MIT
#include "quadcert/report/trajectory_csv.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "quadcert/control/attitude.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/model/plant.h"
#include "quadcert/report/output_folder.h"

namespace qc {

namespace {

/// Significant digits of every number: enough to resolve 1e-10 relative changes (the position
/// error band of the paper is 0.02 m on a 5 m circle), short enough to keep the file small.
constexpr int kCsvSignificantDigits = 10;

/// One column: its name and how to read it from a record.
struct Column {
  std::string name;
  std::function<double(const SampleRecord&)> value;
};

std::vector<Column> make_columns() {
  std::vector<Column> c;
  c.push_back({"t_s", [](const SampleRecord& r) { return r.t_s; }});
  const char* pos[3] = {"x_m", "y_m", "z_m"};
  const char* vel[3] = {"vx_m_s", "vy_m_s", "vz_m_s"};
  for (int i = 0; i < 3; ++i) {
    c.push_back({pos[i], [i](const SampleRecord& r) { return r.state[kX + i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({vel[i], [i](const SampleRecord& r) { return r.state[kVx + i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({std::string(axis_name(i)) + "_rad",
                 [i](const SampleRecord& r) { return r.state[kPhi + i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({std::string(axis_name(i)) + "_rate_rad_s",
                 [i](const SampleRecord& r) { return r.state[kPhiDot + i]; }});
  }
  const char* pos_ref[3] = {"x_ref_m", "y_ref_m", "z_ref_m"};
  const char* vel_ref[3] = {"vx_ref_m_s", "vy_ref_m_s", "vz_ref_m_s"};
  const char* acc_ref[3] = {"ax_ref_m_s2", "ay_ref_m_s2", "az_ref_m_s2"};
  const char* err[3] = {"x_err_m", "y_err_m", "z_err_m"};
  for (int i = 0; i < 3; ++i) {
    c.push_back({pos_ref[i], [i](const SampleRecord& r) { return r.ref_position_m[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({vel_ref[i], [i](const SampleRecord& r) { return r.ref_velocity_m_s[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({acc_ref[i], [i](const SampleRecord& r) { return r.ref_accel_m_s2[i]; }});
  }
  // Position errors x̃1 = x - x^d etc. of (7), and their Euclidean norm.
  for (int i = 0; i < 3; ++i) {
    c.push_back(
        {err[i], [i](const SampleRecord& r) { return r.state[kX + i] - r.ref_position_m[i]; }});
  }
  c.push_back({"position_error_m", [](const SampleRecord& r) {
                 double e2 = 0.0;
                 for (int i = 0; i < 3; ++i) {
                   const double e = r.state[kX + i] - r.ref_position_m[i];
                   e2 += e * e;
                 }
                 return std::sqrt(e2);
               }});
  for (int i = 0; i < 3; ++i) {
    c.push_back({"tau" + std::to_string(i + 1) + "_m_s2",
                 [i](const SampleRecord& r) { return r.virtual_accel[i]; }});
  }
  c.push_back({"thrust_cmd_N", [](const SampleRecord& r) { return r.thrust_cmd_N; }});
  c.push_back({"thrust_applied_N", [](const SampleRecord& r) { return r.thrust_applied_N; }});
  for (int i = 0; i < 3; ++i) {
    c.push_back({std::string(axis_name(i)) + "_target_rad",
                 [i](const SampleRecord& r) { return r.target_angle_rad[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    const std::string a = axis_name(i);
    c.push_back(
        {a + "_rate_ref_rad_s", [i](const SampleRecord& r) { return r.rate_ref_rad_s[i]; }});
    c.push_back({a + "_z1", [i](const SampleRecord& r) { return r.z1[i]; }});
    c.push_back({a + "_z2", [i](const SampleRecord& r) { return r.z2[i]; }});
    c.push_back({a + "_f_true", [i](const SampleRecord& r) { return r.f_true[i]; }});
    c.push_back({a + "_torque_cmd_Nm", [i](const SampleRecord& r) { return r.torque_cmd_Nm[i]; }});
    c.push_back(
        {a + "_torque_applied_Nm", [i](const SampleRecord& r) { return r.torque_applied_Nm[i]; }});
  }
  for (int i = 0; i < 4; ++i) {
    c.push_back({"rotor" + std::to_string(i + 1) + "_rad_s",
                 [i](const SampleRecord& r) { return r.rotor_speed_rad_s[i]; }});
  }
  c.push_back({"saturated", [](const SampleRecord& r) { return r.saturated ? 1.0 : 0.0; }});
  const char* force[3] = {"ext_fx_N", "ext_fy_N", "ext_fz_N"};
  for (int i = 0; i < 3; ++i) {
    c.push_back({force[i], [i](const SampleRecord& r) { return r.ext_force_N[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({"ext_" + std::string(axis_name(i)) + "_torque_Nm",
                 [i](const SampleRecord& r) { return r.ext_torque_Nm[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({std::string(axis_name(i)) + "_meas_rad",
                 [i](const SampleRecord& r) { return r.measured_angle_rad[i]; }});
  }
  for (int i = 0; i < 3; ++i) {
    c.push_back({std::string(axis_name(i)) + "_rate_meas_rad_s",
                 [i](const SampleRecord& r) { return r.measured_rate_rad_s[i]; }});
  }
  return c;
}

const std::vector<Column>& columns() {
  static const std::vector<Column> kColumns = make_columns();
  return kColumns;
}

}  // namespace

const std::vector<std::string>& trajectory_csv_columns() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const auto& c : columns()) names.push_back(c.name);
    return names;
  }();
  return kNames;
}

int trajectory_csv_column(const std::string& name) {
  const auto& names = trajectory_csv_columns();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i) + 1;
  }
  throw std::out_of_range("trajectory.csv has no column " + name);
}

std::vector<double> trajectory_row(const SampleRecord& record) {
  std::vector<double> row;
  row.reserve(columns().size());
  for (const auto& c : columns()) row.push_back(c.value(record));
  return row;
}

std::string csv_number(double value) {
  return format_significant(value, kCsvSignificantDigits, "nan");
}

namespace {

std::string header_row() {
  std::string out;
  const auto& cols = columns();
  for (std::size_t j = 0; j < cols.size(); ++j) {
    if (j > 0) out += ',';
    out += cols[j].name;
  }
  return out + '\n';
}

void append_row(std::string& out, const SampleRecord& r) {
  const auto& cols = columns();
  for (std::size_t j = 0; j < cols.size(); ++j) {
    if (j > 0) out += ',';
    out += csv_number(cols[j].value(r));
  }
  out += '\n';
}

}  // namespace

std::string trajectory_csv(const std::vector<SampleRecord>& log) {
  std::string out;
  // A row is at most ~17 characters per column.
  constexpr std::size_t kCharsPerCellEstimate = 17;
  out.reserve((log.size() + 1) * columns().size() * kCharsPerCellEstimate);
  out += header_row();
  for (const auto& r : log) append_row(out, r);
  return out;
}

void write_trajectory_csv(const std::filesystem::path& path, const std::vector<SampleRecord>& log,
                          const std::function<void(double)>& progress) {
  throw_if_interrupted();
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  TemporaryFile tmp(path);  // removed by its destructor unless committed
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.path().string() + " for writing");
    std::string chunk = header_row();
    for (std::size_t k = 0; k < log.size(); ++k) {
      append_row(chunk, log[k]);
      if ((k + 1) % kCsvRowsPerPoll == 0 || k + 1 == log.size()) {
        out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
        chunk.clear();
        if (!out) throw std::runtime_error("cannot write " + tmp.path().string());
        if (progress) progress(double(k + 1) / double(log.size()));
        test_hold("csv", "(" + tmp.path().string() + ")");
        throw_if_interrupted();
      }
    }
    out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.path().string());
  }
  throw_if_interrupted();
  tmp.commit();
  note_output_file(path);
}

}  // namespace qc
