// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The checkpoint of a gain-region run: DIR/gain-region.checkpoint holds the configuration hash
/// (report/gain_region_report.h) and the exact state of the branch and bound after a chunk of
/// boxes (certify/gain_region.h), so that the same command resumes an interrupted run without
/// redoing a decided box. It is written atomically (a temporary file renamed into place), so a
/// kill at any moment leaves either the previous checkpoint or the new one.
///
/// The checkpoint is not an output file: it is not listed in DIR/.quadcert-manifest, so opening
/// the folder for the resumed run (report/output_folder.h) does not remove it; the finished run
/// removes it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "certify/gain_region.h"

namespace qc {

/// DIR/gain-region.checkpoint.
std::filesystem::path gain_region_checkpoint_path(const std::filesystem::path& dir);

/// Writes the checkpoint of `states` for the configuration `config_hash` atomically. Throws
/// std::runtime_error naming the path on an I/O failure.
void write_gain_region_checkpoint(const std::filesystem::path& dir, const std::string& config_hash,
                                  const std::vector<const RegionState*>& states);

/// The state in DIR's checkpoint; empty when there is none. Throws InvalidInput (naming the
/// file and both hashes) when it was written for another configuration, and when it is
/// damaged; either way it is never mixed in and nothing is written.
std::optional<GainRegionState> read_gain_region_checkpoint(const std::filesystem::path& dir,
                                                           const GainRegionOptions& options,
                                                           const std::string& config_hash);

/// Removes DIR's checkpoint (a finished run). Returns whether there was one.
bool remove_gain_region_checkpoint(const std::filesystem::path& dir);

}  // namespace qc
