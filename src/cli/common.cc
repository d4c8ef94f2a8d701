// SPDX-License-Identifier: MIT
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "quadcert/cli/commands.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/report/output_folder.h"

namespace qc::cli {

namespace {

/// Width of the progress bar on stderr [characters].
constexpr int kProgressBarWidth = 30;

/// When the program started (static initialisation, before main()).
const auto g_program_start = std::chrono::steady_clock::now();

}  // namespace

bool show_progress() { return ::isatty(STDERR_FILENO) == 1; }

double command_wall_time_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - g_program_start).count();
}

std::uint64_t parse_seed(const std::string& text, const std::string& option) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, value);
  const bool digits_only =
      !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits_only || r.ec != std::errc() || r.ptr != end) {
    throw InvalidInput(option + " = " + text + ": must be an integer in [0, 18446744073709551615]");
  }
  return value;
}

int parse_threads(const std::string& text, const std::string& option) {
  int value = -1;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, value);
  const bool digits_only =
      !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits_only || r.ec != std::errc() || r.ptr != end || value > kMaxThreads) {
    throw InvalidInput(option + " = " + text + ": must be an integer in [0, " +
                       std::to_string(kMaxThreads) +
                       "] (0: all cores; more threads than cores only add overhead)");
  }
  return value;
}

void add_threads_option(CLI::App* sub, std::string& text) {
  sub->add_option("--threads", text,
                  "worker threads, 0 to " + std::to_string(kMaxThreads) + " (0: all cores)")
      ->type_name("INT")
      ->capture_default_str();
}

namespace {

/// An MPI launcher's process count from `name`; 1 when unset or not a number.
long launcher_size(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) return 1;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end != v && *end == '\0' ? n : 1;
}

}  // namespace

void refuse_mpi_launch(const std::string& command) {
  const long size = std::max(launcher_size("OMPI_COMM_WORLD_SIZE"), launcher_size("PMI_SIZE"));
  if (size <= 1) return;
  throw InvalidInput(command + ": started by mpirun with " + std::to_string(size) +
                     " processes, but " + command +
                     " does not share work between processes (only gain-region does), so each "
                     "process would run the whole job and write the same files; run it without "
                     "mpirun");
}

void check_output_folder_writable(const std::string& dir, const std::string& option) {
  namespace fs = std::filesystem;
  check_output_folder(dir, option);
  // The folder the run creates first (the outermost missing one), or a probe inside `dir`.
  std::error_code ec;
  fs::path probe;
  const bool exists = fs::exists(fs::status(dir, ec));
  if (exists) {
    probe = fs::path(dir) / (".quadcert-probe." + std::to_string(::getpid()));
  } else {
    probe = fs::path(dir);
    while (probe.has_parent_path() && probe.parent_path() != probe &&
           !fs::exists(fs::status(probe.parent_path(), ec))) {
      probe = probe.parent_path();
    }
  }
  if (::mkdir(probe.c_str(), S_IRWXU) != 0) {
    if (errno == EEXIST) return;  // created meanwhile (another rank of gain-region's mpirun)
    const std::string why = std::string(" (") + std::strerror(errno) + ")";
    const fs::path parent = probe.has_parent_path() ? probe.parent_path() : fs::path(".");
    throw InvalidInput(option + " = '" + dir + "': " +
                       (exists ? "the folder cannot be written" + why
                               : "cannot be created in '" + parent.string() + "'" + why));
  }
  ::rmdir(probe.c_str());
}

std::function<void(const std::string&, double)> progress_printer(const std::string& command) {
  if (!show_progress()) return {};
  return [command, last_stage = std::string(), last_percent = -1](const std::string& stage,
                                                                  double fraction) mutable {
    const int percent = static_cast<int>(fraction * 100.0);
    if (stage == last_stage && percent == last_percent) return;
    if (stage != last_stage && !last_stage.empty()) std::fputc('\n', stderr);
    last_stage = stage;
    last_percent = percent;
    const int filled = static_cast<int>(fraction * kProgressBarWidth);
    std::string bar(static_cast<std::size_t>(std::max(0, filled)), '#');
    bar.resize(kProgressBarWidth, '.');
    std::fprintf(stderr, "\r%s: %s [%s] %3d%%", command.c_str(), stage.c_str(), bar.c_str(),
                 percent);
    if (percent >= 100) {
      std::fputc('\n', stderr);
      last_stage.clear();
    }
    std::fflush(stderr);
  };
}

std::string wall_time_line(double computation_s) {
  return "wall time: computation " + format_significant(computation_s, 3) + " s, whole command " +
         format_significant(command_wall_time_s(), 3) + " s";
}

int report_interrupt(const Interrupted& e) {
  const CleanupReport cleaned = clean_up_after_interrupt();
  if (show_progress()) std::fputc('\n', stderr);
  std::cerr << "quadcert: " << e.what() << ": stopped";
  if (cleaned.stopped_children > 0)
    std::cerr << "; stopped " << cleaned.stopped_children << " child process(es)";
  std::cerr << "; removed " << cleaned.removed_files.size() << " temporary file(s)";
  for (const auto& f : cleaned.removed_files) std::cerr << " " << f.string();
  const auto kept = output_files_written();
  if (kept.empty()) {
    std::cerr << "; kept: no file of this run\n";
  } else {
    std::cerr << "; kept " << kept.size() << " complete file(s) of this run:";
    for (const auto& f : kept) std::cerr << " " << f.string();
    std::cerr << " (listed in " << kOutputManifestFile
              << ", removed by the next run into the same folder)\n";
  }
  return e.exit_status();
}

}  // namespace qc::cli
