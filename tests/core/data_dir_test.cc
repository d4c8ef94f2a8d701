// SPDX-License-Identifier: MIT
#include "quadcert/core/data_dir.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "quadcert/core/error.h"
#include "quadcert/scenario/scenario_toml.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

/// Sets QUADCERT_DATA_DIR for one test and restores it afterwards.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::string& value) {
    if (const char* old = std::getenv("QUADCERT_DATA_DIR")) old_ = old;
    ::setenv("QUADCERT_DATA_DIR", value.c_str(), 1);
  }
  ~DataDirEnv() {
    if (old_.empty()) {
      ::unsetenv("QUADCERT_DATA_DIR");
    } else {
      ::setenv("QUADCERT_DATA_DIR", old_.c_str(), 1);
    }
  }

 private:
  std::string old_;
};

// The test programs live in <build>/tests: the data folder is <build>/share/quadcert, found
// one level up from the binary, not through a compiled-in path.
TEST(DataDir, FoundNextToTheBinaryWithoutTheEnvironment) {
  const DataDirEnv unset("");
  const auto found = find_data_dir();
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, library_binary_path().parent_path().parent_path() / "share" / "quadcert");
  EXPECT_TRUE(fs::is_regular_file(*found / "scenarios" / "paper-sim.toml"));
}

TEST(DataDir, TheEnvironmentComesFirst) {
  const fs::path dir = fs::temp_directory_path() / ("qc-data-dir-" + std::to_string(::getpid()));
  fs::create_directories(dir / "scenarios");
  std::ofstream(dir / "scenarios" / "only-here.toml") << "name = \"only-here\"\n";
  {
    const DataDirEnv env(dir.string());
    ASSERT_EQ(find_data_dir(), dir);
    EXPECT_EQ(resolve_scenario_path("only-here"), (dir / "scenarios" / "only-here.toml").string());
    // The other data folder is not searched: paper-sim is unknown here, and the message names
    // the folders that were.
    try {
      resolve_scenario_path("paper-sim");
      ADD_FAILURE() << "paper-sim resolved outside QUADCERT_DATA_DIR";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "scenarios" / "paper-sim.toml").string()),
                std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(DataDir, AnEnvironmentThatIsNotAFolderIsBadInputNamingIt) {
  const DataDirEnv env("/nonexistent/quadcert-data");
  try {
    find_data_dir();
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("QUADCERT_DATA_DIR = '/nonexistent/quadcert-data'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace qc
