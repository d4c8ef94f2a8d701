// SPDX-License-Identifier: MIT
#include "quadcert/report/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "quadcert/core/error.h"
#include "quadcert/report/atomic_file.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("qc_of_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputFolderTest, CheckRejectsEmptyAndNonFolderPathsAndWritesNothing) {
  EXPECT_THROW(check_output_folder(""), InvalidInput);
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THROW(check_output_folder(dir_ / "file"), InvalidInput);
  EXPECT_THROW(check_output_folder(dir_ / "file" / "sub"), InvalidInput);
  EXPECT_NO_THROW(check_output_folder(dir_ / "new" / "deeper"));
  EXPECT_NO_THROW(check_output_folder(dir_));
  EXPECT_FALSE(fs::exists(dir_ / "new"));
}

TEST_F(OutputFolderTest, CheckNamesTheOptionAndTheReason) {
  try {
    check_output_folder("", "--out");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--out = '': ", 0), 0u) << e.what();
  }
}

TEST_F(OutputFolderTest, FilesWrittenWhileOpenAreListedAndRemovedByTheNextRun) {
  {
    const OutputFolder folder(dir_ / "out");
    write_file_atomic(dir_ / "out" / "a.json", "{}");
    write_file_atomic(dir_ / "out" / "sub" / "b.csv", "1");
    ASSERT_EQ(folder.written().size(), 2u);
    EXPECT_EQ(folder.written()[1], fs::path("sub/b.csv"));
  }
  EXPECT_EQ(read_output_manifest(dir_ / "out").size(), 2u);
  std::ofstream(dir_ / "out" / "user.txt") << "mine";
  {
    const OutputFolder folder(dir_ / "out");
    EXPECT_EQ(folder.removed().size(), 2u);
    EXPECT_TRUE(folder.written().empty());
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "a.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "sub"));  // left empty, so removed
  EXPECT_TRUE(fs::exists(dir_ / "out" / "user.txt"));
  EXPECT_TRUE(read_output_manifest(dir_ / "out").empty());
}

TEST_F(OutputFolderTest, AddModeKeepsThePreviousRunsFiles) {
  {
    const OutputFolder folder(dir_);
    write_file_atomic(dir_ / "check.json", "{}");
  }
  {
    const OutputFolder folder(dir_, OutputFolder::Mode::kAdd);
    write_file_atomic(dir_ / "replay-3.csv", "t");
  }
  EXPECT_TRUE(fs::exists(dir_ / "check.json"));
  const auto listed = read_output_manifest(dir_);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0], fs::path("check.json"));
  EXPECT_EQ(listed[1], fs::path("replay-3.csv"));
}

TEST_F(OutputFolderTest, FilesOutsideTheFolderAreNeitherListedNorRemoved) {
  std::ofstream(dir_ / "outside.txt") << "keep";
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / kOutputManifestFile) << "../outside.txt\n/etc/hostname\n";
  {
    const OutputFolder folder(dir_ / "out");
    EXPECT_TRUE(folder.removed().empty());
    write_file_atomic(dir_ / "elsewhere.txt", "x");
    EXPECT_TRUE(folder.written().empty());
  }
  EXPECT_TRUE(fs::exists(dir_ / "outside.txt"));
}

}  // namespace
}  // namespace qc
