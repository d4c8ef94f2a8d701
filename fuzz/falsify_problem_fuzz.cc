// SPDX-License-Identifier: MIT
// falsify problem files (`quadcert falsify --problem FILE`): the bytes are written to a file and
// read by load_falsify_problem_file (it takes a path), then the problem is built and checked as
// run_falsify_command does before any search: the method, the search options, the work bound.
#include "fuzz_support.h"
#include "quadcert/falsify/search.h"
#include "quadcert/scenario/falsify_problem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = qc::fuzz::scratch_dir() / "problem.toml";
  qc::fuzz::write_file(path, qc::fuzz::text_of(data, size));
  qc::fuzz::accept_or_reject([&] {
    qc::FalsifySpec spec =
        qc::merge_falsify_specs(qc::load_falsify_problem_file(path.string()), qc::FalsifySpec{});
    if (spec.method.empty()) spec.method = "all";
    const qc::FalsifyProblem problem = qc::build_falsify_problem(spec);
    qc::SearchOptions options;
    if (spec.budget) options.budget = *spec.budget;
    if (spec.seed) options.seed = *spec.seed;
    options.validate();
    std::vector<qc::FalsifyMethod> methods;
    if (spec.method == "all") {
      for (qc::FalsifyMethod m : qc::all_falsify_methods())
        if (qc::method_applies(m, problem)) methods.push_back(m);
    } else {
      const qc::FalsifyMethod m = qc::parse_falsify_method(spec.method);
      if (!qc::method_applies(m, problem)) return false;  // the command's InvalidInput
      methods.push_back(m);
    }
    qc::check_falsify_work(problem, options, methods);
    return true;
  });
  return 0;
}
