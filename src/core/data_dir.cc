// SPDX-License-Identifier: MIT
#include "quadcert/core/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>

#include "quadcert/core/error.h"

namespace qc {

namespace fs = std::filesystem;

fs::path library_binary_path() {
  Dl_info info{};
  // The address of this function lies in the binary that was linked with the library.
  if (::dladdr(reinterpret_cast<void*>(&library_binary_path), &info) != 0 &&
      info.dli_fname != nullptr && info.dli_fname[0] != '\0') {
    std::error_code ec;
    fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) return p;
  }
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

std::optional<fs::path> find_data_dir() {
  std::error_code ec;
  if (const char* env = std::getenv("QUADCERT_DATA_DIR"); env != nullptr && env[0] != '\0') {
    if (!fs::is_directory(fs::status(env, ec))) {
      throw InvalidInput(std::string("QUADCERT_DATA_DIR = '") + env +
                         "': not a folder (must name a quadcert data folder, "
                         "<prefix>/share/quadcert, holding scenarios/; or unset it)");
    }
    return fs::path(env);
  }
  const fs::path binary = library_binary_path();
  if (binary.empty()) return std::nullopt;
  fs::path dir = binary.parent_path();
  for (int level = 0; level <= kDataDirSearchDepth && !dir.empty(); ++level) {
    const fs::path candidate = dir / "share" / "quadcert";
    if (fs::is_directory(fs::status(candidate / "scenarios", ec))) return candidate;
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return std::nullopt;
}

}  // namespace qc
