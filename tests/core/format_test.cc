// SPDX-License-Identifier: MIT
#include "quadcert/core/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace qc {
namespace {

TEST(FormatTest, NumbersPrintInTheShortestFormThatReadsBack) {
  EXPECT_EQ(format_number(-9.81), "-9.81");
  EXPECT_EQ(format_number(0.05), "0.05");
  EXPECT_EQ(format_number(1400.0), "1400");
  for (double x : {0.1, 1.0 / 3.0, 2.9e4, 5e-324, 1.7976931348623157e308}) {
    EXPECT_EQ(std::strtod(format_number(x).c_str(), nullptr), x);
  }
}

TEST(FormatTest, UndefinedNumbersPrintAsNotAvailable) {
  EXPECT_EQ(format_number(std::nan("")), "n/a");
  EXPECT_EQ(format_number(std::nan(""), "NaN"), "NaN");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_significant(0.123456, 3), "0.123");
}

TEST(FormatTest, ShellQuoteLeavesSafeWordsAndQuotesTheRest) {
  EXPECT_EQ(shell_quote("--set=attitude.roll.alpha1=20"), "--set=attitude.roll.alpha1=20");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

}  // namespace
}  // namespace qc
