// SPDX-License-Identifier: MIT
// A reused --out folder describes one run: the files the previous quadcert run wrote there
// (its .quadcert-manifest) are removed, a user's other files are kept.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

class OutputFolderCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("qc_outdir_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int run(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && '" + QUADCERT_BINARY + "' " + args +
                            " > /dev/null 2> '" + dir_.string() + "/stderr.txt'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string read(const fs::path& p) const {
    std::ifstream in(dir_ / p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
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
