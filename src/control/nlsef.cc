// SPDX-License-Identifier: MIT
#include "quadcert/control/nlsef.h"

#include "quadcert/core/error.h"

namespace qc {

template <>
void NlsefGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".alpha1", alpha1);
  require(std::isfinite(sigma1) && sigma1 > 0.0 && sigma1 <= 1.0, prefix + ".sigma1", sigma1,
          "in (0, 1]");
  require_non_negative(prefix + ".delta2", delta2);
}

}  // namespace qc
