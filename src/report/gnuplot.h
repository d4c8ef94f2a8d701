// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Renders PNG plots by running gnuplot as a program on a script.

#include <filesystem>
#include <string>

namespace qc {

/// Result of one gnuplot run.
struct PlotResult {
  bool rendered = false;  ///< the PNG exists and gnuplot exited with 0
  std::string message;    ///< gnuplot's error output when not rendered
};

/// True when a gnuplot program can be run.
bool gnuplot_available();

/// Runs gnuplot on `script` in `workdir` (relative data paths are relative to it). The script
/// writes its output with `set output @OUTPUT@`: the placeholder is replaced by a temporary
/// name, which is renamed to `png_path` when gnuplot has finished.
PlotResult render_png(const std::string& script, const std::filesystem::path& png_path,
                      const std::filesystem::path& workdir);

/// Quotes a path for a gnuplot string literal.
std::string gnuplot_quote(const std::filesystem::path& p);

}  // namespace qc
