// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The scalar metrics of one run by the names summary.json gives them (report/summary_json.h
/// writes them from this list, and gain-region's `performance` condition reads them by name), so
/// the list of names exists once.

#include <string>
#include <utility>
#include <vector>

#include "quadcert/sim/closed_loop.h"

namespace qc {

/// (name, value) of every scalar metric of SimulationMetrics, in summary.json's order: NaN or
/// infinite when undefined (summary.json writes those as null).
std::vector<std::pair<std::string, double>> run_metrics(const SimulationResult& result);

/// The per-axis metrics by their summary.json path, "axes.<roll|pitch|yaw>.<rms_angle_error_rad|
/// rms_eso_error_after_1s|max_abs_f|rms_torque_Nm>", in summary.json's order (falsify's spec
/// objective reads them by these names).
std::vector<std::pair<std::string, double>> axis_run_metrics(const SimulationResult& result);

}  // namespace qc
