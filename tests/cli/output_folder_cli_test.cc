// SPDX-License-Identifier: MIT
// A reused --out folder describes one run: the files the previous quadcert run wrote there
// (its .quadcert-manifest) are removed, a user's other files are kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/cli_run.h"

namespace {

namespace fs = std::filesystem;

/// stdout is not kept (only the files in the --out folder matter here).
class OutputFolderCliTest : public qc::test::CliTest {
 protected:
  OutputFolderCliTest() { stdout_target_ = "/dev/null"; }
};

TEST_F(OutputFolderCliTest, ASecondRunRemovesTheFirstRunsFilesAndKeepsTheUsersFiles) {
  ASSERT_EQ(run("simulate --duration 0.1 --compare --no-plots --out out"), 0) << read("stderr.txt");
  ASSERT_TRUE(fs::exists(dir_ / "out/adrc/trajectory.csv"));
  ASSERT_TRUE(fs::exists(dir_ / "out/compare.md"));
  std::ofstream(dir_ / "out/notes.txt") << "mine\n";
  fs::create_directories(dir_ / "out/adrc/extra");
  std::ofstream(dir_ / "out/adrc/extra/keep.txt") << "mine too\n";

  ASSERT_EQ(run("simulate --duration 0.1 --no-plots --out out"), 0) << read("stderr.txt");
  // The --compare run's files are gone; its folders too unless a user file is in them.
  EXPECT_FALSE(fs::exists(dir_ / "out/compare.md"));
  EXPECT_FALSE(fs::exists(dir_ / "out/compare.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out/pid"));
  EXPECT_FALSE(fs::exists(dir_ / "out/adrc/trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out/adrc/extra/keep.txt"));
  EXPECT_EQ(read("out/notes.txt"), "mine\n");
  // The new run's files, and a manifest that lists exactly them.
  EXPECT_TRUE(fs::exists(dir_ / "out/trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out/summary.json"));
  const std::string manifest = read("out/.quadcert-manifest");
  EXPECT_NE(manifest.find("\ntrajectory.csv\n"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\nsummary.json\n"), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find("compare"), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find("notes.txt"), std::string::npos) << manifest;
}

TEST_F(OutputFolderCliTest, AManifestEntryOutsideTheFolderIsNeverDeleted) {
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "outside.txt") << "keep\n";
  std::ofstream(dir_ / "out/.quadcert-manifest") << "# quadcert\n../outside.txt\n"
                                                 << (dir_ / "outside.txt").string() << "\n";
  ASSERT_EQ(run("simulate --duration 0.01 --no-plots --out out"), 0) << read("stderr.txt");
  EXPECT_EQ(read("outside.txt"), "keep\n");
}

}  // namespace
