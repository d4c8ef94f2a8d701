// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The outputs of `quadcert falsify` (falsify/search.h): DIR/falsify.json, DIR/disturbance.csv
/// (the best disturbance as a time series on the system's grid: t_s,d_m_s2 on the error
/// system, t_s,omega_rad_s3 on the inner loop), DIR/response.csv (t_s, one column per
/// disturbance channel named with its unit, closed-loop: per searched channel as named in
/// disturbance.csv, then the two responses it causes), DIR/history.csv (best value against
/// evaluations, per method) and the gnuplot PNGs disturbance.png, response.png, history.png. For
/// closed-loop, disturbance.csv is the added series of the best run (scenario/disturbance_csv.h,
/// exact) and DIR/scenario.toml the effective scenario of that run (search variables applied),
/// which `quadcert simulate
/// --scenario DIR/scenario.toml --disturbance-file DIR/disturbance.csv` replays bit for bit.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "quadcert/falsify/search.h"

namespace qc {

/// What the report needs besides the result: the problem and how it was asked for.
struct FalsifyReportInput {
  const FalsifyProblem* problem = nullptr;
  const SearchOptions* options = nullptr;
  std::string method_word;  ///< the --method word ("all" or one method)
  std::string replay;       ///< the command line that reproduces the run (closed-loop: the
                            ///< quadcert simulate run of the best disturbance)
  std::string rerun = "";   ///< closed-loop: the falsify command line itself ("" otherwise)
};

/// One method's entry (the keys of the issue: method, budget, evaluations, best_value, ...).
nlohmann::json method_json(const FalsifyProblem& problem, const MethodResult& r, long budget,
                           double threshold);

/// falsify.json: the problem, the best entry's keys at top level, and for --method all one
/// entry per method plus the comparison.
nlohmann::json falsify_json(const FalsifyReportInput& in, const FalsifyResult& result);

/// Writes every file into `dir` (created); returns the plot status by file name.
std::map<std::string, std::string> write_falsify_outputs(const FalsifyReportInput& in,
                                                         const FalsifyResult& result,
                                                         const std::filesystem::path& dir,
                                                         bool plots);

}  // namespace qc
