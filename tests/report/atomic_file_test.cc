// SPDX-License-Identifier: MIT
#include "quadcert/report/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace qc {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("qc_atomic_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesTheContentAndCreatesParentFolders) {
  const fs::path p = dir_ / "a" / "b" / "out.txt";
  write_file_atomic(p, std::string("line 1\nline 2\0binary", 20));
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(read(p), std::string("line 1\nline 2\0binary", 20));
}

TEST_F(AtomicFileTest, LeavesNoTemporaryFileBehind) {
  write_file_atomic(dir_ / "out.csv", "t_s\n0\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.csv");
  }
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFileTest, OverwritesAnExistingFile) {
  const fs::path p = dir_ / "summary.json";
  write_file_atomic(p, "a much longer first version of the file\n");
  write_file_atomic(p, "short\n");
  EXPECT_EQ(read(p), "short\n");  // not truncated-over: the old tail is gone
}

TEST_F(AtomicFileTest, ThrowsWhenTheFolderCannotBeCreated) {
  write_file_atomic(dir_ / "file", "x");
  // A regular file is in the way of the parent folder.
  EXPECT_THROW(write_file_atomic(dir_ / "file" / "child.txt", "y"), std::runtime_error);
}

}  // namespace
}  // namespace qc
