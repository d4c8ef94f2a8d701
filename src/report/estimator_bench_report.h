// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Output of the estimator benchmark (estimators/bench.h), in the report layer: estimators.json
/// (every number, NaN written as null), estimators.md (Markdown tables and the findings), and
/// gnuplot PNGs:
///   signal_<name>.png        z2 against f for each signal at the default gains, per T;
///   convergence_vs_gain.png  convergence time (absolute band, step, no noise) against κ;
///   noise_gain_vs_gain.png   noise gain (step, largest noise level) against κ;
///   map_T<ms>ms.png          where each estimator converges over (κ, δ1), per T, with the
///                            reference point (κ = 1, the nominal δ1) circled and the fixed
///                            values (T, the step, b0, α, the gains κ scales) in the title.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quadcert/estimators/bench.h"

namespace qc {

/// Everything, as one JSON document (NaN and infinities become null).
nlohmann::json bench_to_json(const EstimatorBenchResult& result);
/// The document without "records", and the records alone (estimators.json writes them one a line).
nlohmann::json bench_to_json_without_records(const EstimatorBenchResult& result);
nlohmann::json bench_records_json(const EstimatorBenchResult& result);
std::string bench_to_markdown(const EstimatorBenchResult& result);

struct BenchOutputs {
  std::vector<std::filesystem::path> files;  ///< written
  std::vector<std::string> plot_errors;      ///< plots that gnuplot could not render
};

/// The gnuplot script of map_T<ms>ms.png for sample period `period` (an index into
/// options.sample_periods_s); its data inline, output to @OUTPUT@ (report/gnuplot.h).
std::string estimator_bench_map_script(const EstimatorBenchResult& result, int period);

/// Writes every output into `dir` (created), each file atomically. Plots only if `plots`;
/// `progress` is called with the fraction of plots done. Throws qc::Interrupted after a signal.
BenchOutputs write_bench_outputs(const EstimatorBenchResult& result,
                                 const std::filesystem::path& dir, bool plots,
                                 const std::function<void(double)>& progress = {});

}  // namespace qc
