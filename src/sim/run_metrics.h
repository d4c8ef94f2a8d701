// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The scalar metrics of one run by the names summary.json gives them (report/summary_json.h
/// writes them from this list, and gain-region's `performance` condition reads them by name), so
/// the list of names exists once.

#include <string>
#include <utility>
#include <vector>

#include "sim/closed_loop.h"

namespace qc {

/// (name, value) of every scalar metric of SimulationMetrics, in summary.json's order: NaN or
/// infinite when undefined (summary.json writes those as null).
std::vector<std::pair<std::string, double>> run_metrics(const SimulationResult& result);

}  // namespace qc
