// SPDX-License-Identifier: MIT
#include "quadcert/report/gnuplot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace qc {
namespace {

namespace fs = std::filesystem;

class GnuplotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("qc_gnuplot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int count_entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(GnuplotTest, QuoteDoublesSingleQuotes) { EXPECT_EQ(gnuplot_quote("a'b c"), "'a''b c'"); }

TEST_F(GnuplotTest, RendersAPngWhenGnuplotExists) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "sine.png";
  const PlotResult r = render_png(
      "set terminal pngcairo size 200,120\nset output @OUTPUT@\nplot sin(x)\n", png, dir_);
  ASSERT_TRUE(r.rendered) << r.message;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  // The PNG signature (ISO/IEC 15948, 5.2): 89 50 4E 47 0D 0A 1A 0A.
  const unsigned char expected[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<unsigned char>(magic[i]), expected[i]) << i;
  EXPECT_EQ(count_entries(), 1);  // no script, error or temporary file left
}

TEST_F(GnuplotTest, ReportsABadScriptWithoutLeavingAFile) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path png = dir_ / "bad.png";
  const PlotResult r = render_png(
      "set terminal pngcairo\nset output @OUTPUT@\nplot 'no-such-file.csv' using 1:2\n", png, dir_);
  EXPECT_FALSE(r.rendered);
  EXPECT_FALSE(r.message.empty());
  EXPECT_FALSE(fs::exists(png));
  EXPECT_EQ(count_entries(), 0);
}

}  // namespace
}  // namespace qc
