// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The data folder: the scenarios (scenarios/NAME.toml, scenarios/reach/), the example
/// configurations of gain-region and estimator-bench (configs/) and the example falsify problems
/// (falsify-problems/) that quadcert reads at run time. No source path is compiled in; the folder
/// is looked up, first found wins:
///   1. the environment variable QUADCERT_DATA_DIR (when set and not empty; it must name a
///      folder, otherwise qc::InvalidInput names the variable and its value);
///   2. share/quadcert in the folder of the binary that holds the library's code (the program,
///      a program linked with the installed library, or the Python module) or in one of its
///      ancestors, up to kDataDirSearchDepth levels up: <prefix>/bin/quadcert finds
///      <prefix>/share/quadcert, <prefix>/lib/python3/dist-packages/quadcert/_quadcert.so too,
///      and the build tree has <build>/share/quadcert (symbolic links to the source folders);
///   3. none: scenario names are then looked up in ./scenarios only.

#include <filesystem>
#include <optional>
#include <vector>

namespace qc {

/// Most folder levels above the binary searched for share/quadcert.
inline constexpr int kDataDirSearchDepth = 4;

/// The data folder (see the file comment), or nullopt when none is found.
/// Throws InvalidInput when QUADCERT_DATA_DIR is set to something that is not a folder.
std::optional<std::filesystem::path> find_data_dir();

/// The file of the binary (program or shared object) that holds the library's code; empty when
/// the system does not say.
std::filesystem::path library_binary_path();

}  // namespace qc
