// SPDX-License-Identifier: MIT
#include "quadcert/report/reach_run.h"

#include <optional>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/scenario/reach_spec_toml.h"

namespace qc {

std::vector<ArchQuadRun> plan_reach(const ReachRequest& a, const ReachOptionNames& names) {
  if (a.system != "arch-quad") {
    const auto it = names.find("system");
    throw InvalidInput((it == names.end() ? std::string("system") : it->second) + " = '" +
                       a.system +
                       "': not a system quadcert reach knows (known: arch-quad; the paper's "
                       "closed loop from a scenario is not supported yet)");
  }
  const std::vector<double> deltas =
      a.deltas.empty() ? std::vector<double>(kArchQuadDeltas.begin(), kArchQuadDeltas.end())
                       : a.deltas;
  std::optional<ReachSpecFile> spec;
  if (!a.spec.empty()) spec = load_reach_spec(a.spec);
  std::vector<ArchQuadRun> runs;
  for (double d : deltas) {
    ArchQuadRun run;
    run.options.delta = d;
    run.options.flowpipe.step_s = a.step_s;
    run.options.max_pieces = a.max_pieces;
    run.options.simulations = a.simulations;
    run.options.seed = a.seed;
    run.options.threads = a.threads;
    if (spec) run.options.requirements = spec->requirements;
    try {
      run.options.validate();
    } catch (const InvalidInput& e) {
      if (spec && std::string(e.what()).rfind("requirement[", 0) == 0) {
        throw spec_range_error(e, *spec);
      }
      // Name the option rather than the library key.
      std::string what = e.what();
      for (const auto& [key, option] : names) {
        if (what.rfind(key, 0) == 0) {
          what = option + what.substr(key.size());
          break;
        }
      }
      throw InvalidInput(what);
    }
    runs.push_back(run);
  }
  return runs;
}

std::string reach_command_text(const ReachRequest& a, const std::vector<ArchQuadRun>& runs) {
  std::string cmd = "quadcert reach --system " + shell_quote(a.system);
  if (!a.spec.empty()) cmd += " --spec " + shell_quote(a.spec);
  for (const auto& run : runs) cmd += " --delta " + format_number(run.options.delta);
  cmd += " --step " + format_number(a.step_s) + " --max-pieces " + std::to_string(a.max_pieces) +
         " --simulations " + std::to_string(a.simulations) + " --seed " + std::to_string(a.seed) +
         " --out " + shell_quote(a.out);
  if (a.no_plots) cmd += " --no-plots";
  return cmd;
}

}  // namespace qc
