// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// disturbance.csv, the added force/torque series of sim/disturbance.h DisturbanceSeries as
/// text: the header kDisturbanceCsvHeader, then one row per controller sample k,
///   t_s,force_x_N,force_y_N,force_z_N,torque_roll_Nm,torque_pitch_Nm,torque_yaw_Nm
/// with t_s = k·T and every number in the shortest form that reads back to the same double
/// (core/format.h format_number), so that writing and reading is exact: `quadcert falsify
/// --system closed-loop` writes it and `quadcert simulate --disturbance-file` reads it.

#include <string>

#include "quadcert/sim/disturbance.h"

namespace qc {

/// The first line of disturbance.csv.
inline constexpr const char* kDisturbanceCsvHeader =
    "t_s,force_x_N,force_y_N,force_z_N,torque_roll_Nm,torque_pitch_Nm,torque_yaw_Nm";

/// The file's text (header and one row per sample, each line ending in '\n').
std::string disturbance_series_csv(const DisturbanceSeries& series);

/// Parses the text of a disturbance.csv for a run at sample period `sample_period_s`. Throws
/// InvalidInput naming `source` and the line when the header differs, a row has not 7 numbers,
/// a number is not finite, or row k's t_s is not k·T (relative tolerance 1e-9): the file was
/// written for another sample period.
DisturbanceSeries parse_disturbance_series_csv(const std::string& text, double sample_period_s,
                                               const std::string& source);

/// Reads and parses `path` (InvalidInput if it cannot be read).
DisturbanceSeries load_disturbance_series_csv(const std::string& path, double sample_period_s);

}  // namespace qc
