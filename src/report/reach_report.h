// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The outputs of `quadcert reach` (reach/arch_quad.h): reach.json (the verdicts with their
/// margins and witnesses, the pieces, the method, its settings and the specification, the
/// final enclosure of every state, the enclosure of each bounded state per flowpipe step beside
/// the simulations' range, the command), flowpipe-delta-D.csv per Δ (every state's enclosure
/// over each step beside the simulations' range, as a time series) and, per bounded state,
/// x3-height-delta-D.png (its band, the simulations' range and the bounds); index.html shows
/// the verdicts, slacks and witnesses with the plots embedded (self-contained).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "quadcert/reach/arch_quad.h"

namespace qc {

/// One reach run of the ARCH QUAD benchmark: the options and the result.
struct ArchQuadRun {
  ArchQuadReachOptions options;
  ArchQuadReachResult result;
};

/// The files written (relative to the folder) and the plots gnuplot could not render.
struct ReachOutputs {
  std::vector<std::string> files;
  std::vector<std::string> plot_errors;
};

/// Writes the outputs of `runs` into `dir` (created; each file atomically). `command` is the
/// command line recorded in reach.json.
ReachOutputs write_reach_outputs(const std::vector<ArchQuadRun>& runs, const std::string& command,
                                 const std::filesystem::path& dir, bool plots);

/// The JSON document of reach.json, as text.
std::string reach_json_text(const std::vector<ArchQuadRun>& runs, const std::string& command);

}  // namespace qc
