// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What `quadcert falsify` does before the search and around its report, shared by the program
/// (cli/falsify_command.cc) and the Python module (python/module.cc), so that both search the
/// same problem and write the same falsify.json: the spec given merged over a problem file, the
/// problem built, the options and methods validated, the work bounded, and the replay commands.

#include <cstdint>
#include <string>
#include <vector>

#include "quadcert/falsify/search.h"
#include "quadcert/report/falsify_report.h"
#include "quadcert/scenario/falsify_problem.h"

namespace qc {

/// A validated falsify run, before the search.
struct FalsifyPlan {
  FalsifySpec spec;  ///< the given spec over the problem file's; method "all" when not given
  FalsifyProblem problem;
  SearchOptions options;
  std::vector<FalsifyMethod> methods;  ///< "all": every method that applies
};

/// Merges `given` over the problem file `problem_file` (none when empty), builds the problem and
/// validates budget, seed and method (errors name where the problem file set them) and the
/// total work (check_falsify_work). The search options start from `base` (its threads and
/// stop_at_counterexample: what the command line sets besides the spec); the spec's budget and
/// seed override it. Throws InvalidInput.
FalsifyPlan plan_falsify(const FalsifySpec& given, const std::string& problem_file,
                         const SearchOptions& base = {});

/// The `quadcert falsify ...` command line that reruns the search into `out` (the thread count
/// changes no result, falsify/search.h, and is not part of it).
std::string falsify_replay_command(const FalsifySpec& spec, long budget, std::uint64_t seed,
                                   bool stop_at_counterexample, const std::string& out);

/// The report input of a run written into `out`: the replay command (closed-loop: the
/// `quadcert simulate` run of the best disturbance, and `rerun` the falsify command). Points into
/// `plan`, which must outlive it.
FalsifyReportInput falsify_report_input(const FalsifyPlan& plan, const std::string& out);

}  // namespace qc
