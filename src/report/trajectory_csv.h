// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// trajectory.csv: the decimated log of one run (sim/closed_loop.h SampleRecord), one row per
/// record, with a header row of column names. Units are in the names (`_m`, `_rad_s`, `_Nm`).
/// Numbers are written with 10 significant digits; NaN is written as `nan` (z1, z2 of the PID
/// baseline), infinities as `inf` / `-inf`.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "quadcert/sim/closed_loop.h"

namespace qc {

/// The column names of trajectory.csv, in order.
const std::vector<std::string>& trajectory_csv_columns();

/// 1-based index of column `name` (for gnuplot `using`). Throws std::out_of_range if unknown.
int trajectory_csv_column(const std::string& name);

/// The values of one row, in the order of trajectory_csv_columns(), unrounded (the CSV writes
/// them with csv_number; the Python module returns them as they are).
std::vector<double> trajectory_row(const SampleRecord& record);
/// The whole CSV text: the header, then one row per record of `log`.
std::string trajectory_csv(const std::vector<SampleRecord>& log);

/// Writes trajectory_csv(log) to `path` row by row through a qc::TemporaryFile (the memory of
/// one row, not of the whole text), renamed into place when complete and reported to the open
/// output folder. Polls for an interrupt every kCsvRowsPerPoll rows (qc::Interrupted; the
/// temporary file is removed) and calls `progress` with the fraction written. Throws
/// std::runtime_error when the file cannot be written.
void write_trajectory_csv(const std::filesystem::path& path, const std::vector<SampleRecord>& log,
                          const std::function<void(double)>& progress = {});

/// Rows written between two interrupt polls and progress calls (about 1 ms of writing).
inline constexpr std::size_t kCsvRowsPerPoll = 1000;

/// One number as written in the CSV ("%.10g"; "nan", "inf", "-inf").
std::string csv_number(double value);

}  // namespace qc
