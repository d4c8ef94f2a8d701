// SPDX-License-Identifier: MIT
#include "quadcert/core/error.h"

#include <cmath>

namespace qc {

void require_finite(const std::string& key, double value) {
  require(std::isfinite(value), key, value, "a finite number");
}

void require_positive(const std::string& key, double value) {
  require(std::isfinite(value) && value > 0.0, key, value, "finite and > 0");
}

void require_non_negative(const std::string& key, double value) {
  require(std::isfinite(value) && value >= 0.0, key, value, "finite and >= 0");
}

void require_in_range(const std::string& key, double value, double lo, double hi) {
  require(std::isfinite(value) && value >= lo && value <= hi, key, value,
          "in [" + detail::describe_value(lo) + ", " + detail::describe_value(hi) + "]");
}

}  // namespace qc
