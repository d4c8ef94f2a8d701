// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Output files are written to a temporary name in the same folder and renamed when complete,
/// so an interrupted run never leaves a truncated file that looks finished.

#include <filesystem>
#include <string>

namespace qc {

/// Writes `content` to `path` atomically (qc::TemporaryFile + rename). Creates parent folders.
/// Reports the finished file to the open output folder (report/output_folder.h). Throws
/// qc::Interrupted after a signal (the temporary file is removed).
/// Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace qc
