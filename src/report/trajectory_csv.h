// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// trajectory.csv: the decimated log of one run (sim/closed_loop.h SampleRecord), one row per
/// record, with a header row of column names. Units are in the names (`_m`, `_rad_s`, `_Nm`).
/// Numbers are written with 10 significant digits; NaN is written as `nan` (z1, z2 of the PID
/// baseline), infinities as `inf` / `-inf`.

#include <string>
#include <vector>

#include "sim/closed_loop.h"

namespace qc {

/// The column names of trajectory.csv, in order.
const std::vector<std::string>& trajectory_csv_columns();

/// 1-based index of column `name` (for gnuplot `using`). Throws std::out_of_range if unknown.
int trajectory_csv_column(const std::string& name);

/// The whole CSV text: the header, then one row per record of `log`.
std::string trajectory_csv(const std::vector<SampleRecord>& log);

/// One number as written in the CSV ("%.10g"; "nan", "inf", "-inf").
std::string csv_number(double value);

}  // namespace qc
