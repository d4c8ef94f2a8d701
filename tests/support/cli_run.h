// SPDX-License-Identifier: MIT
// Shared scaffolding of the end-to-end tests: a fresh temporary folder per test, and running the
// built program (QUADCERT_BINARY) in it with its exit status and output captured.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace qc::test {

/// A new empty folder under the system temporary folder, unique to this object (mkdtemp, so
/// tests running in parallel under ctest -j never share one); removed with everything in it
/// when the object goes. The owner's permissions on the folder are restored first, so a test
/// may make it read-only.
class TempDir {
 public:
  /// Creates `<tmp>/<prefix>XXXXXX`; throws std::runtime_error if mkdtemp fails.
  explicit TempDir(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("mkdtemp failed for " + pattern);
    }
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, ignored);
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The whole content of the file at `p` (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `quadcert <args>` through the shell in folder `dir`, stdout into `stdout_target` and
/// stderr into `stderr_target` (paths relative to `dir`, or absolute, or /dev/null). `args` is
/// shell text, so quoting in it works as on a command line. Returns the exit status, -1 if the
/// program did not exit normally.
inline int run_quadcert(const std::filesystem::path& dir, const std::string& args,
                        const std::string& stdout_target = "stdout.txt",
                        const std::string& stderr_target = "stderr.txt") {
  const std::string cmd = "cd '" + dir.string() + "' && '" + QUADCERT_BINARY + "' " + args +
                          " > '" + stdout_target + "' 2> '" + stderr_target + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Fixture of the CLI tests: each test gets its own TempDir `dir_`; `run` runs quadcert in it
/// with stdout and stderr into `stdout_target_` and `stderr_target_` (dir_/stdout.txt and
/// dir_/stderr.txt unless a derived fixture sets others in its constructor); `read` reads a
/// file relative to dir_.
class CliTest : public ::testing::Test {
 protected:
  /// Runs `quadcert <args>` in dir_; returns the exit status.
  int run(const std::string& args) const {
    return run_quadcert(dir_, args, stdout_target_, stderr_target_);
  }
  std::string read(const std::filesystem::path& p) const { return read_text(dir_ / p); }

  TempDir temp_{"qc_cli_"};
  std::filesystem::path dir_ = temp_.path();
  std::string stdout_target_ = "stdout.txt";
  std::string stderr_target_ = "stderr.txt";
};

}  // namespace qc::test
