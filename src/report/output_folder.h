// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The output folder of a run (`--out DIR`): checked before any computation, and left
/// describing one run.
///
/// quadcert keeps in each folder it writes a manifest, DIR/.quadcert-manifest, listing (one
/// relative path a line) the files that run wrote there. Opening the folder for a new run
/// removes the files the previous manifest lists (and the sub-folders they leave empty), never
/// any other file: a user's own files in DIR stay. Every file the run completes is added to
/// the manifest as soon as it is complete, so that the files of an interrupted run are also
/// removed by the next one.

#include <filesystem>
#include <string>
#include <vector>

namespace qc {

/// The manifest's file name inside an output folder.
inline constexpr const char* kOutputManifestFile = ".quadcert-manifest";

/// Throws InvalidInput ("<option> = '<dir>': <why>") unless `dir` can hold a run's files: it
/// is not empty, and it is either an existing folder that can be written, or does not exist
/// and its nearest existing ancestor is a folder that can be written (it will be created).
/// Writes nothing.
void check_output_folder(const std::filesystem::path& dir, const std::string& option = "--out");

/// One run's output folder (see the file comment). While it exists, write_file_atomic,
/// render_png and the trajectory CSV writer report each completed file under it.
class OutputFolder {
 public:
  enum class Mode {
    kReplace,  ///< a new run: remove what the previous run listed
    kAdd,      ///< add to the previous run's files (lyapunov-check --replay)
  };
  /// Creates `dir`, removes (kReplace) the files of the previous manifest, writes the new
  /// manifest. Throws std::runtime_error on an I/O failure.
  explicit OutputFolder(std::filesystem::path dir, Mode mode = Mode::kReplace);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// Files (relative to dir) completed by this run, in order.
  const std::vector<std::filesystem::path>& written() const { return written_; }
  /// Files (relative to dir) of the previous run that were removed.
  const std::vector<std::filesystem::path>& removed() const { return removed_; }

  /// Records `file` (absolute, or relative to the working folder) when it lies in dir.
  /// Returns whether it did.
  bool note(const std::filesystem::path& file);

 private:
  void write_manifest() const;
  std::filesystem::path dir_, absolute_dir_;
  std::vector<std::filesystem::path> kept_;  ///< kAdd: the previous run's files
  std::vector<std::filesystem::path> written_;
  std::vector<std::filesystem::path> removed_;
};

/// Tells the open output folders that `file` is complete (the writers call it).
void note_output_file(const std::filesystem::path& file);

/// Every file completed in an output folder so far by this process (as the writer named it),
/// for the message of an interrupted run.
std::vector<std::filesystem::path> output_files_written();

/// The manifest of `dir` (relative paths); empty when there is none.
std::vector<std::filesystem::path> read_output_manifest(const std::filesystem::path& dir);

}  // namespace qc
