// SPDX-License-Identifier: MIT
#include "quadcert/control/position_law.h"

#include "quadcert/core/error.h"

namespace qc {

template <>
void PositionAxisGainsOf<double>::validate(const std::string& prefix) const {
  require_positive(prefix + ".m", m);
  require_positive(prefix + ".n", n);
  require_positive(prefix + ".k", k);
  require_positive(prefix + ".l", l);
}

void PositionGains::validate(const std::string& prefix) const {
  static const char* const kNames[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) axis[i].validate(prefix + "." + kNames[i]);
}

}  // namespace qc
