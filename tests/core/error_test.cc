// SPDX-License-Identifier: MIT
#include "quadcert/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace qc {
namespace {

TEST(ErrorTest, MessageNamesKeyValueAndAllowedRange) {
  try {
    require_positive("vehicle.mass_kg", -0.5);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("vehicle.mass_kg"), std::string::npos);
    EXPECT_NE(msg.find("-0.5"), std::string::npos);
    EXPECT_NE(msg.find("> 0"), std::string::npos);
  }
}

TEST(ErrorTest, NonFiniteValuesAreRejected) {
  EXPECT_THROW(require_positive("k", std::numeric_limits<double>::infinity()), InvalidInput);
  EXPECT_THROW(require_non_negative("k", std::nan("")), InvalidInput);
  EXPECT_THROW(require_finite("k", std::nan("")), InvalidInput);
  EXPECT_THROW(require_in_range("k", 2.0, 0.0, 1.0), InvalidInput);
  EXPECT_NO_THROW(require_in_range("k", 1.0, 0.0, 1.0));
  EXPECT_NO_THROW(require_non_negative("k", 0.0));
}

TEST(ErrorTest, InvalidInputIsAnInvalidArgument) {
  EXPECT_THROW(require_positive("k", 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace qc
