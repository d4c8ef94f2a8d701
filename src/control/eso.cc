// SPDX-License-Identifier: MIT
#include "quadcert/control/eso.h"

#include "quadcert/core/error.h"

namespace qc {

template <>
void EsoGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".beta1", beta1);
  require_positive(prefix + ".beta2", beta2);
  require_positive(prefix + ".b0", b0);
  require(std::isfinite(alpha) && alpha > 0.0 && alpha <= 1.0, prefix + ".eso_alpha", alpha,
          "in (0, 1]");
  require_non_negative(prefix + ".delta1", delta1);
}

}  // namespace qc
