// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// estimator-bench's TOML configuration, read at the edge with the scenario reader's machinery
/// (scenario/toml_reader.h): strict keys, "<file>:<line>:<column>: <key>" in every message, and
/// the place that set each key for the range errors of EstimatorBenchOptions::validate().
/// reports/estimator-bench/default-config.toml lists every key.

#include <string>

#include "quadcert/estimators/bench.h"

namespace qc {

/// Reads a configuration from its text; `source` names it in messages. Throws InvalidInput.
EstimatorBenchOptions parse_bench_config(const std::string& toml_text, const std::string& source);
/// Reads a configuration file. Throws InvalidInput (also for an unreadable file).
EstimatorBenchOptions load_bench_config(const std::string& path);

}  // namespace qc
