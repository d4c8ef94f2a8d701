// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The checkpoint of a gain-region run: DIR/gain-region.checkpoint holds the configuration hash
/// (report/gain_region_report.h) and the exact state of the branch and bound after a chunk of
/// boxes (certify/gain_region.h), so that the same command resumes an interrupted run without
/// redoing a decided box. It is written atomically (a temporary file renamed into place), so a
/// kill at any moment leaves either the previous checkpoint or the new one.
///
/// File format 2: the strings (core/bytes.h: a uint64 length, then the bytes) "QCGRCKPT2", the
/// configuration hash, the quadcert version and the encoded run state
/// (certify/checkpoint_codec.h), then the FNV-1a 64 checksum (core/bytes.h) of every byte
/// before it. A file whose checksum does not match (a byte changed, cut short, extended) is
/// refused as damaged; a format-1 file (no checksum, magic "QCGRCKPT1") is refused by its
/// format number.
///
/// The checkpoint is not an output file: it is not listed in DIR/.quadcert-manifest, so opening
/// the folder for the resumed run (report/output_folder.h) does not remove it; the finished run
/// removes it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/certify/gain_region.h"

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

/// Removes DIR's temporary checkpoint files (`.gain-region.checkpoint.tmp.PID[.N]`, core/
/// interrupt.h's TemporaryFile) left by a process that no longer runs (a kill -9 between the
/// write and the rename); a temporary of a live process (another run into DIR) or of this
/// one, and any other file, stays. Returns the paths removed.
std::vector<std::filesystem::path> remove_stale_checkpoint_temporaries(
    const std::filesystem::path& dir);

}  // namespace qc
