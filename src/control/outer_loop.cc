// SPDX-License-Identifier: MIT
#include "quadcert/control/outer_loop.h"

#include "quadcert/core/error.h"

namespace qc {

template <>
void OuterLoopGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".kp", kp);
  require_non_negative(prefix + ".td", td);
}

}  // namespace qc
