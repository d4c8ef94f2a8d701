// SPDX-License-Identifier: MIT
/// @file
/// `quadcert gain-region [--config FILE | --preset NAME] [--set KEY=VALUE]... [--out DIR]
/// [--threads N] [--no-maps] [--recheck]`: certified gain regions (certify/gain_region.h). Writes
/// DIR/region.json and DIR/index.html (report/gain_region_report.h). Exit status 0 when the
/// paper's point is not falsified under any condition, 1 when it is (a finding), 2 for bad input
/// (nothing is written).

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "core/format.h"
#include "report/gain_region_report.h"
#include "scenario/gain_region_toml.h"

namespace qc::cli {

namespace {

struct GainRegionArgs {
  std::string config;
  std::string preset;
  std::vector<std::string> sets;
  std::string out = "out/gain-region";
  int threads = 0;
  bool no_maps = false;
  bool recheck = false;
};

int run_gain_region_command(const GainRegionArgs& a) {
  if (a.config.empty() == a.preset.empty()) {
    std::string known;
    for (const auto& n : gain_region_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw InvalidInput(
        "gain-region: give exactly one of --config FILE or --preset NAME (presets: " + known + ")");
  }
  GainRegionOptions options = a.config.empty() ? gain_region_preset(a.preset, a.sets)
                                               : load_gain_region_config(a.config, a.sets);
  options.threads = a.threads;
  options.recheck = a.recheck;
  options.validate();
  GainRegionReportContext ctx;
  ctx.replay_base =
      "quadcert gain-region " + (a.config.empty() ? "--preset " + shell_quote(a.preset)
                                                  : "--config " + shell_quote(a.config));
  for (const auto& s : a.sets) ctx.replay_base += " --set " + shell_quote(s);
  ctx.command_line = ctx.replay_base + " --out " + shell_quote(a.out);
  ctx.render_maps = !a.no_maps;
  const GainRegionResult result = run_gain_region(options);
  write_gain_region_report(result, ctx, a.out);
  bool paper_point_falsified = false;
  bool recheck_failed = false;
  for (std::size_t i = 0; i < result.rechecks.size(); ++i) {
    if (result.regions[i].condition == "performance") continue;  // judged by simulation only
    const RecheckResult& rc = result.rechecks[i];
    std::cout << result.regions[i].condition << ": MPFI recheck at " << rc.precision_bits
              << " bits: " << rc.agreed << " of " << rc.certified_boxes
              << " certified boxes agree\n";
    recheck_failed = recheck_failed || !rc.disagreements.empty();
  }
  for (const auto& r : result.regions) {
    if (r.condition == "performance") {
      const long samples = long(r.summary.at("samples"));
      const long violations = long(r.summary.at("violations"));
      std::cout << "performance: " << (violations == 0 ? "holds-on-samples" : "falsified") << " ("
                << violations << " of " << samples << " simulated samples violate the bound, "
                << format_significant(r.seconds, 3) << " s; never certified)";
      if (r.reference) {
        std::cout << "; paper's point: " << to_string(r.reference->verdict);
        paper_point_falsified =
            paper_point_falsified || r.reference->verdict == Verdict::kFalsified;
      }
      std::cout << "\n";
      continue;
    }
    std::cout << r.condition << ": certified " << format_significant(100 * r.certified_fraction, 4)
              << " %, falsified " << format_significant(100 * r.falsified_fraction, 4)
              << " %, undecided " << format_significant(100 * r.undecided_fraction, 4) << " % ("
              << r.boxes_evaluated << " boxes, " << format_significant(r.seconds, 3) << " s)";
    if (r.reference) {
      std::cout << "; paper's point: " << to_string(r.reference->verdict);
      paper_point_falsified = paper_point_falsified || r.reference->verdict == Verdict::kFalsified;
    }
    std::cout << "\n";
  }
  std::cout << "Wrote " << a.out << "/region.json and " << a.out << "/index.html\n";
  if (recheck_failed) {
    std::cerr << "gain-region: the MPFI recheck disagrees with a certificate (internal failure)\n";
    return kExitFailure;
  }
  return paper_point_falsified ? kExitClaimViolated : kExitOk;
}

}  // namespace

void register_gain_region(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GainRegionArgs>();
  auto* sub = app.add_subcommand(
      "gain-region",
      "Certified gain regions: decide conditions (ESO stability, saturation, V1 decrease, ...) "
      "over boxes of gains by interval branch and bound");
  sub->add_option("--config", args->config, "TOML configuration (scenario/gain_region_toml.h)");
  sub->add_option("--preset", args->preset,
                  "built-in configuration: eso-gains, eso-delta-T, position-gains, alpha1-m1, "
                  "v1-ultimate-bound");
  sub->add_option("--set", args->sets, "override one config key: KEY=VALUE (repeatable)");
  sub->add_option("--out", args->out, "output folder")->capture_default_str();
  sub->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-maps", args->no_maps, "skip the gnuplot maps");
  sub->add_flag("--recheck", args->recheck,
                "re-evaluate every certified box with MPFI (113 bits); exit 3 on disagreement");
  sub->callback([args, &exit_code] { exit_code = run_gain_region_command(*args); });
}

}  // namespace qc::cli
