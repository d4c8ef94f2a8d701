// SPDX-License-Identifier: MIT
#include "quadcert/report/output_folder.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"

namespace qc {

namespace fs = std::filesystem;

namespace {

/// The first line of a manifest (a comment: lines starting with '#' are not paths).
constexpr const char* kManifestHeader =
    "# quadcert: the files the last run wrote in this folder; the next run removes them";

std::mutex g_open_mutex;
std::vector<OutputFolder*>& open_folders() {
  static std::vector<OutputFolder*> folders;
  return folders;
}

/// Every file completed in an output folder during this process (kept after the folder object
/// is gone: an interrupt unwinds it before main() says what was kept).
std::vector<fs::path>& completed_files() {
  static std::vector<fs::path> files;
  return files;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

/// A manifest entry is safe to delete only when it stays inside the folder.
bool safe_relative(const fs::path& p) {
  if (p.empty() || p.is_absolute()) return false;
  for (const auto& part : p) {
    if (part == ".." || part == ".") return false;
  }
  return true;
}

}  // namespace

void check_output_folder(const fs::path& dir, const std::string& option) {
  const std::string head = option + " = " + quoted(dir) + ": ";
  if (dir.empty()) {
    throw InvalidInput(head +
                       "must name a folder (an empty path would write into the current "
                       "folder)");
  }
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InvalidInput(head + "exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      throw InvalidInput(head + "the folder cannot be written (" + std::strerror(errno) + ")");
    }
    return;
  }
  // The folder will be created: its nearest existing ancestor must be a writable folder.
  fs::path ancestor = dir;
  while (true) {
    ancestor = ancestor.has_parent_path() && ancestor.parent_path() != ancestor
                   ? ancestor.parent_path()
                   : fs::path(".");
    const auto ast = fs::status(ancestor, ec);
    if (fs::exists(ast)) {
      if (!fs::is_directory(ast)) {
        throw InvalidInput(head + "cannot be created: " + quoted(ancestor) + " is not a folder");
      }
      if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
        throw InvalidInput(head + "cannot be created in " + quoted(ancestor) + " (" +
                           std::strerror(errno) + ")");
      }
      return;
    }
    if (ancestor == ".") return;  // unreachable in practice: "." exists
  }
}

std::vector<fs::path> read_output_manifest(const fs::path& dir) {
  std::vector<fs::path> files;
  std::ifstream in(dir / kOutputManifestFile);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    files.emplace_back(line);
  }
  return files;
}

OutputFolder::OutputFolder(fs::path dir, Mode mode) : dir_(std::move(dir)) {
  fs::create_directories(dir_);
  absolute_dir_ = fs::weakly_canonical(fs::absolute(dir_));
  const auto previous = read_output_manifest(dir_);
  if (mode == Mode::kAdd) {
    for (const auto& f : previous) {
      if (safe_relative(f)) kept_.push_back(f);
    }
  } else {
    for (const auto& f : previous) {
      if (!safe_relative(f)) continue;  // never delete outside the folder
      const fs::path p = dir_ / f;
      std::error_code ec;
      const auto st = fs::symlink_status(p, ec);
      if (!fs::is_regular_file(st) && !fs::is_symlink(st)) continue;
      if (fs::remove(p, ec)) removed_.push_back(f);
      // Remove the sub-folders this leaves empty (fs::remove removes only empty folders).
      for (fs::path parent = f.parent_path(); !parent.empty(); parent = parent.parent_path()) {
        if (!fs::is_empty(dir_ / parent, ec) || !fs::remove(dir_ / parent, ec)) break;
      }
    }
  }
  write_manifest();
  std::lock_guard<std::mutex> lock(g_open_mutex);
  open_folders().push_back(this);
}

OutputFolder::~OutputFolder() {
  std::lock_guard<std::mutex> lock(g_open_mutex);
  std::erase(open_folders(), this);
}

bool OutputFolder::note(const fs::path& file) {
  const fs::path abs = fs::weakly_canonical(fs::absolute(file));
  const fs::path rel = abs.lexically_relative(absolute_dir_);
  if (!safe_relative(rel)) return false;
  if (std::find(written_.begin(), written_.end(), rel) != written_.end()) return true;
  written_.push_back(rel);
  write_manifest();
  return true;
}

void OutputFolder::write_manifest() const {
  TemporaryFile tmp(dir_ / kOutputManifestFile);
  {
    std::ofstream out(tmp.path(), std::ios::trunc);
    out << kManifestHeader << "\n";
    for (const auto& f : kept_) {
      if (std::find(written_.begin(), written_.end(), f) == written_.end())
        out << f.string() << "\n";
    }
    for (const auto& f : written_) out << f.string() << "\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.path().string());
  }
  tmp.commit();
}

void note_output_file(const fs::path& file) {
  std::lock_guard<std::mutex> lock(g_open_mutex);
  // The innermost open folder that contains the file records it.
  for (auto it = open_folders().rbegin(); it != open_folders().rend(); ++it) {
    if ((*it)->note(file)) {
      completed_files().push_back(file);
      return;
    }
  }
}

std::vector<fs::path> output_files_written() {
  std::lock_guard<std::mutex> lock(g_open_mutex);
  return completed_files();
}

}  // namespace qc
