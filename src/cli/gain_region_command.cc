// SPDX-License-Identifier: MIT
/// @file
/// `quadcert gain-region [--config FILE | --preset NAME] [--set KEY=VALUE]... [--out DIR]
/// [--threads N] [--no-maps] [--recheck] [--checkpoint-interval-s S] [--restart]`: certified gain
/// regions (certify/gain_region.h). Writes DIR/region.json and DIR/index.html
/// (report/gain_region_report.h); checkpoints to DIR/gain-region.checkpoint and resumes from it
/// (report/gain_region_checkpoint.h); under mpirun the ranks share the boxes
/// (certify/mpi_exchange.h) and rank 0 writes. Exit status 0 when the
/// reference point (the paper's unless overridden) is not falsified under any condition, 1 when
/// it is (a finding), 2 for bad input (nothing is written).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "quadcert/certify/mpi_exchange.h"
#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/report/gain_region_checkpoint.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace qc::cli {

namespace {

struct GainRegionArgs {
  std::string config;
  std::string preset;
  std::vector<std::string> sets;
  std::string out = "out/gain-region";
  std::string threads = "0";  ///< --threads, parsed by parse_threads
  bool no_maps = false;
  bool recheck = false;
  double checkpoint_interval_s = 5.0;
  bool restart = false;
};

/// Largest share of the run spent writing checkpoints (a checkpoint holds every leaf, so it
/// grows with the run; past this share the interval stretches).
constexpr double kCheckpointOverheadShare = 0.1;

/// Shortest time between two progress lines on a terminal [s] (about what the eye follows).
constexpr double kProgressPeriodS = 0.2;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

long boxes_in(const std::vector<const RegionState*>& states) {
  long n = 0;
  for (const RegionState* s : states) n += s->boxes_evaluated;
  return n;
}

/// The progress line of gain-region on a terminal: condition, level, boxes decided, volume
/// fractions, rate, and the time left for the level being decided (the levels below it are
/// not known yet: each undecided box may split).
class RegionProgress {
 public:
  RegionProgress(std::size_t conditions, long boxes_before)
      : conditions_(conditions), boxes_before_(boxes_before) {}
  void show(std::size_t index, const std::string& condition,
            const std::vector<const RegionState*>& states) {
    const double now = seconds_since(start_);
    if (now - last_ < kProgressPeriodS) return;
    last_ = now;
    const RegionState& s = *states.back();
    const long done_here = boxes_in(states) - boxes_before_;
    const double rate = now > 0.0 ? double(done_here) / now : 0.0;
    const double pending =
        std::max(0.0, 1.0 - s.certified_volume - s.falsified_volume - s.undecided_volume);
    const double level_left =
        rate > 0.0 ? double(s.level.size() - std::min(s.level_done, s.level.size())) / rate : 0.0;
    const int depth = s.level.empty() ? 0 : s.level.front().depth;
    std::fprintf(stderr,
                 "\rgain-region: %s (%zu/%zu) depth %d: %ld boxes, certified %s %%, falsified "
                 "%s %%, undecided %s %%, pending %s %%; %ld boxes/s; this depth done in %s s   ",
                 condition.c_str(), index + 1, conditions_, depth, s.boxes_evaluated,
                 format_significant(100 * s.certified_volume, 3).c_str(),
                 format_significant(100 * s.falsified_volume, 3).c_str(),
                 format_significant(100 * s.undecided_volume, 3).c_str(),
                 format_significant(100 * pending, 3).c_str(), std::lround(rate),
                 format_significant(level_left, 2).c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void end_line() {
    if (shown_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  std::size_t conditions_;
  long boxes_before_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_ = -1.0;
  bool shown_ = false;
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
  const int threads = parse_threads(a.threads);
  options.threads = threads;
  options.recheck = a.recheck;
  options.validate();
  require(std::isfinite(a.checkpoint_interval_s) && a.checkpoint_interval_s >= 0.0,
          "--checkpoint-interval-s", a.checkpoint_interval_s, ">= 0 (0: after every chunk)");
  check_output_folder_writable(a.out, "--out");
  const std::string hash = gain_region_config_hash(options);
  // A checkpoint of another configuration is refused here, before anything is written.
  std::optional<GainRegionState> resume;
  if (!a.restart) resume = read_gain_region_checkpoint(a.out, options, hash);

  const std::unique_ptr<MpiExchange> mpi = MpiExchange::start_if_launched();
  const bool writer = mpi == nullptr || mpi->rank() == 0;  // rank 0 writes and prints
  if (mpi != nullptr && threads == 0) {
    // Share this machine's cores between its ranks (the result does not depend on it).
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    options.threads = std::max(1, cores / std::max(1, mpi->local_size()));
  }
  std::optional<OutputFolder> folder;  // never lists the checkpoint, so it survives a resume
  if (writer) {
    folder.emplace(a.out);
    // A kill -9 between writing a checkpoint's temporary and renaming it leaves the temporary.
    for (const auto& stale : remove_stale_checkpoint_temporaries(a.out)) {
      std::cout << "Removed " << stale.string() << " (the temporary checkpoint of a process "
                << "that no longer runs)\n";
    }
  }

  const GainRegionReportContext ctx =
      gain_region_report_context(a.config, a.preset, a.sets, a.recheck, a.no_maps, a.out);

  long boxes_before = 0;
  if (resume) {
    std::vector<const RegionState*> states;
    for (const auto& s : resume->conditions) states.push_back(&s);
    boxes_before = boxes_in(states);
    if (writer) {
      std::cout << "Resuming from " << gain_region_checkpoint_path(a.out).string() << ": "
                << boxes_before << " boxes already decided\n";
    }
  }
  GainRegionRunControl control;
  control.resume = resume ? &*resume : nullptr;
  control.exchange = mpi.get();
  control.recheck_here = writer;
  RegionProgress progress(options.conditions.size(), boxes_before);
  const bool show = writer && show_progress();
  auto last_checkpoint = std::chrono::steady_clock::now();
  long checkpointed_boxes = boxes_before;
  double last_write_s = 0.0;  // how long the last checkpoint took to write
  if (writer) {
    control.after_chunk = [&](std::size_t index, const std::vector<const RegionState*>& states,
                              bool stopping) {
      if (show) progress.show(index, options.conditions[index], states);
      // At most one checkpoint per interval, and (interval > 0) at most
      // kCheckpointOverheadShare of the time spent writing checkpoints.
      const double wait_s =
          a.checkpoint_interval_s > 0.0
              ? std::max(a.checkpoint_interval_s, last_write_s / kCheckpointOverheadShare)
              : 0.0;
      if (!stopping && seconds_since(last_checkpoint) < wait_s) return;
      try {
        const auto write_start = std::chrono::steady_clock::now();
        write_gain_region_checkpoint(a.out, hash, states);
        last_write_s = seconds_since(write_start);
      } catch (const std::exception& e) {
        if (mpi != nullptr && mpi->size() > 1) {  // the other ranks wait at the next exchange
          std::cerr << "quadcert: failed: " << e.what() << "\n";
          mpi->abort(kExitFailure);
        }
        throw;
      }
      checkpointed_boxes = boxes_in(states);
      last_checkpoint = std::chrono::steady_clock::now();
    };
  }
  GainRegionResult result;
  try {
    result = run_gain_region(options, control);
  } catch (const Interrupted&) {
    if (show) progress.end_line();
    if (writer) {
      std::cerr << "gain-region: " << gain_region_checkpoint_path(a.out).string() << " holds "
                << checkpointed_boxes << " decided boxes; the same command resumes from it\n";
    }
    throw;
  }
  if (show) progress.end_line();
  bool reference_falsified = false;
  for (const auto& r : result.regions) {
    reference_falsified =
        reference_falsified || (r.reference && r.reference->verdict == Verdict::kFalsified);
  }
  if (!writer) return reference_falsified ? kExitClaimViolated : kExitOk;

  write_gain_region_report(result, ctx, a.out);
  remove_gain_region_checkpoint(a.out);  // the run is complete: nothing to resume
  bool recheck_failed = false;
  for (std::size_t i = 0; i < result.rechecks.size(); ++i) {
    // Only rigorous conditions certify anything to recheck.
    if (result.regions[i].kind != ConditionKind::kRigorous) continue;
    const RecheckResult& rc = result.rechecks[i];
    std::cout << result.regions[i].condition << ": MPFI recheck at " << rc.precision_bits
              << " bits: " << rc.agreed << " of " << rc.certified_boxes
              << " certified boxes agree\n";
    recheck_failed = recheck_failed || !rc.disagreements.empty();
  }
  // The point is the paper's only when it and the fixed inputs are (GainRegionResult).
  const auto reference_name = [&](std::size_t i) -> std::string {
    return i < result.reference_is_papers.size() && result.reference_is_papers[i]
               ? "paper's point"
               : "reference point";
  };
  for (std::size_t i = 0; i < result.regions.size(); ++i) {
    const RegionResult& r = result.regions[i];
    if (r.kind == ConditionKind::kSimulated) {
      // Judged by simulation at samples (certify/sampled_region.h): its own verdict words.
      const long samples = long(r.summary.at("samples"));
      const long violations = long(r.summary.at("violations"));
      const Verdict overall = violations == 0 ? Verdict::kHoldsOnSamples : Verdict::kFalsified;
      std::cout << r.condition << ": " << to_string(overall) << " (" << violations << " of "
                << samples << " simulated samples violate the bound, "
                << format_significant(r.seconds, 3) << " s; never certified)";
      if (r.reference) {
        std::cout << "; " << reference_name(i) << ": " << to_string(r.reference->verdict);
        reference_falsified = reference_falsified || r.reference->verdict == Verdict::kFalsified;
      }
      std::cout << "\n";
      continue;
    }
    std::cout << r.condition << ": certified " << format_significant(100 * r.certified_fraction, 4)
              << " %, falsified " << format_significant(100 * r.falsified_fraction, 4)
              << " %, undecided " << format_significant(100 * r.undecided_fraction, 4) << " % ("
              << r.boxes_evaluated << " boxes, " << format_significant(r.seconds, 3) << " s)";
    if (r.reference) {
      std::cout << "; " << reference_name(i) << ": " << to_string(r.reference->verdict);
    }
    std::cout << "\n";
  }
  if (mpi != nullptr) std::cout << "Decided on " << mpi->size() << " MPI processes\n";
  std::cout << "Wrote " << a.out << "/region.json and " << a.out << "/index.html\n";
  if (recheck_failed) {
    std::cerr << "gain-region: the MPFI recheck disagrees with a certificate (internal failure)\n";
    return kExitFailure;
  }
  return reference_falsified ? kExitClaimViolated : kExitOk;
}

}  // namespace

void register_gain_region(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GainRegionArgs>();
  auto* sub = app.add_subcommand(
      "gain-region",
      "Certified gain regions: decide conditions (ESO stability, saturation, V1 decrease, ...) "
      "over boxes of gains by interval branch and bound");
  sub->footer(
      "Exit status: 0 the reference point (the paper's unless overridden) is not falsified "
      "under any condition; 1 it is falsified under some condition (a finding); 2 bad input "
      "(nothing is written); 3 the MPFI recheck disagrees with a certificate, or an I/O or "
      "internal failure; 130 / 143 stopped by SIGINT / SIGTERM (after writing the checkpoint "
      "the same command resumes from).");
  sub->add_option("--config", args->config, "TOML configuration (scenario/gain_region_toml.h)");
  std::string presets;
  for (const auto& n : gain_region_preset_names()) presets += (presets.empty() ? "" : ", ") + n;
  sub->add_option("--preset", args->preset, "built-in configuration: " + presets);
  sub->add_option("--set", args->sets, "override one config key: KEY=VALUE (repeatable)");
  sub->add_option("--out", args->out, "output folder")->capture_default_str();
  add_threads_option(sub, args->threads);
  sub->add_flag("--no-maps", args->no_maps, "skip the gnuplot maps");
  sub->add_flag("--recheck", args->recheck,
                "re-evaluate every certified box with MPFI (113 bits); exit 3 on disagreement");
  sub->add_option("--checkpoint-interval-s", args->checkpoint_interval_s,
                  "seconds between checkpoints to DIR/gain-region.checkpoint (0: after every "
                  "chunk of boxes); the same command resumes from it")
      ->capture_default_str();
  sub->add_flag("--restart", args->restart,
                "ignore (and overwrite) a checkpoint in DIR instead of resuming from it");
  sub->callback([args, &exit_code] { exit_code = run_gain_region_command(*args); });
}

}  // namespace qc::cli
