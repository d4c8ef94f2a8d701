// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Reports of `quadcert gain-region`: DIR/region.json (every leaf with its verdict and its
/// certificate, the volume fractions, the reference point (called the paper's only when it and
/// the fixed inputs are the paper's values), the fixed inputs each condition read, the MPFI
/// recheck, the tightest margin, the findings, the command and a configuration hash) and
/// DIR/index.html, self-contained: each condition's region map is a PNG rendered by gnuplot and
/// embedded as a base64 data URI.
///
/// Maps show a 2-D slice (the first two parameters) through the reference point: the leaves
/// whose other intervals contain the reference point's coordinates. One parameter gives a 1-D
/// strip. Colours: certified dark blue, undecided mid orange, falsified pale yellow, whose
/// luminances (about 0.2, 0.55 and 0.9) stay distinct in greyscale, and for a condition judged
/// by simulation (performance) holds-on-samples light blue (about 0.7), never drawn as
/// certified or undecided; the reference point is a black circle with a white ring, named with
/// its coordinates in the key. The title states what the map is at: the slice (the reference
/// point's value of every parameter beyond the first two, e.g. r = 1 of v1-ultimate-bound) and
/// every fixed value the condition read (T, delta1, ...: GainRegionResult::fixed_inputs).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quadcert/certify/gain_region.h"

namespace qc {

/// What the report needs beyond the result.
struct GainRegionReportContext {
  std::string command_line;  ///< the command that made the run
  /// "quadcert gain-region --preset X". A replay line is the base, the run's replay_sets
  /// except the reference.<key> ones it sets itself, then its own --set
  /// reference.<key>=<value> for every parameter of the map.
  std::string replay_base;
  bool render_maps = true;                 ///< false: no gnuplot (JSON and HTML without images)
  std::vector<std::string> replay_sets{};  ///< the run's --set KEY=VALUE, unquoted, in order
};

/// The context `quadcert gain-region` records for a run of --config `config` or --preset
/// `preset` (the other empty) with `sets`, --recheck and --no-maps as given, into `out`: the
/// replay base and sets, and the command line (--threads, --checkpoint-interval-s and --restart
/// do not change the report and are not in it). Shared by the program and the Python module.
GainRegionReportContext gain_region_report_context(const std::string& config,
                                                   const std::string& preset,
                                                   const std::vector<std::string>& sets,
                                                   bool recheck, bool no_maps,
                                                   const std::string& out);

/// region.json's content (see the file comment).
nlohmann::ordered_json gain_region_json(const GainRegionResult& result,
                                        const GainRegionReportContext& context);

/// The hash of the configuration (conditions, box, fixed values read, settings, depth,
/// resolution; not the thread count): 16 hex digits of FNV-1a 64 over its canonical JSON.
std::string gain_region_config_hash(const GainRegionOptions& options);

/// Writes region.json, the maps (map-<condition>.png) and index.html into `dir` (created).
/// Throws std::runtime_error on an I/O failure.
void write_gain_region_report(const GainRegionResult& result,
                              const GainRegionReportContext& context,
                              const std::filesystem::path& dir);

/// The gnuplot script of condition `ci`'s map (see the file comment), reading the slice's
/// leaves from `data_file` (one line per leaf: x lo, x hi, y lo, y hi, colour as 0xRRGGBB) and
/// writing to @OUTPUT@ (report/gnuplot.h's render_png).
std::string gain_region_map_script(const GainRegionResult& result, std::size_t ci,
                                   const std::string& data_file);

}  // namespace qc
