// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// What every harness shares: the input as text, the rule that a documented rejection
/// (qc::InvalidInput and its subclasses: the program's exit status 2) is a fine outcome while
/// anything else that escapes a reader (another exception: the program's "failed", exit 3) is a
/// finding, and a scratch folder for the readers that take a path.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <typeinfo>

#include "quadcert/core/error.h"

namespace qc::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Stops the run as a finding (libFuzzer reports the abort and writes the input).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "quadcert fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Runs `read` (the reader as the program calls it). Returns its result, or nothing when it
/// rejected the input with InvalidInput; any other exception is a finding.
template <class Read>
auto accept_or_reject(Read&& read) -> std::optional<decltype(read())> {
  try {
    return read();
  } catch (const InvalidInput&) {
    return std::nullopt;  // documented rejection: exit status 2 in the program
  } catch (const std::exception& e) {
    finding(std::string("a reader threw ") + typeid(e).name() + " (not InvalidInput): " + e.what());
  } catch (...) {
    finding("a reader threw a non-std exception");
  }
}

/// A folder of this process in /dev/shm (memory: a file written and read per input on a disk
/// made the checkpoint harness 10 times slower), else under the temporary directory; removed at
/// exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path base =
        std::filesystem::is_directory(shm, ec) && ::access(shm.c_str(), W_OK) == 0
            ? shm
            : std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("quadcert-fuzz." + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes `bytes` to `path` (replacing it).
inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) finding("cannot write the scratch file " + path.string());
}

}  // namespace qc::fuzz
