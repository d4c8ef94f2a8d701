// SPDX-License-Identifier: MIT
#include "quadcert/scenario/disturbance_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

namespace {
/// Columns of a row: t_s, three forces, three torques.
constexpr int kColumns = 7;
/// Row k's time must be k·T within this relative tolerance (printing k·T is exact; the
/// tolerance only admits a file written with a different but equal-valued T expression).
constexpr double kTimeTolerance = 1e-9;
}  // namespace

std::string disturbance_series_csv(const DisturbanceSeries& s) {
  std::string out = std::string(kDisturbanceCsvHeader) + "\n";
  for (std::size_t k = 0; k < s.force_N.size(); ++k) {
    out += format_number(double(k) * s.sample_period_s);
    for (double v : s.force_N[k]) out += "," + format_number(v);
    for (double v : s.torque_Nm[k]) out += "," + format_number(v);
    out += "\n";
  }
  return out;
}

DisturbanceSeries parse_disturbance_series_csv(const std::string& text, double sample_period_s,
                                               const std::string& source) {
  require_positive("sample_period_s", sample_period_s);
  DisturbanceSeries s;
  s.sample_period_s = sample_period_s;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kDisturbanceCsvHeader) {
    throw InvalidInput(source + ": line 1 must be the header " +
                       std::string(kDisturbanceCsvHeader));
  }
  long line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::string where = source + ": line " + std::to_string(line_no);
    double v[kColumns];
    const char* p = line.data();
    const char* end = p + line.size();
    for (int c = 0; c < kColumns; ++c) {
      const auto r = std::from_chars(p, end, v[c]);
      if (r.ec != std::errc() || !std::isfinite(v[c])) {
        throw InvalidInput(where + ": column " + std::to_string(c + 1) +
                           " is not a finite number (" + line + ")");
      }
      p = r.ptr;
      if (c + 1 < kColumns) {
        if (p == end || *p != ',') {
          throw InvalidInput(where + ": expected " + std::to_string(kColumns) +
                             " comma-separated numbers (" + line + ")");
        }
        ++p;
      }
    }
    if (p != end) {
      throw InvalidInput(where + ": more than " + std::to_string(kColumns) + " columns (" + line +
                         ")");
    }
    const double expected = double(s.force_N.size()) * sample_period_s;
    if (std::abs(v[0] - expected) > kTimeTolerance * std::max(sample_period_s, expected)) {
      throw InvalidInput(
          where + ": t_s = " + format_number(v[0]) + ", expected " + format_number(expected) +
          " (row k at k*T with the scenario's T = " + format_number(sample_period_s) +
          " s; the file was written for another sample period)");
    }
    s.force_N.push_back({v[1], v[2], v[3]});
    s.torque_Nm.push_back({v[4], v[5], v[6]});
  }
  return s;
}

DisturbanceSeries load_disturbance_series_csv(const std::string& path, double sample_period_s) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidInput("--disturbance-file " + path + ": cannot be read");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_disturbance_series_csv(ss.str(), sample_period_s, path);
}

}  // namespace qc
