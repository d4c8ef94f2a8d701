// SPDX-License-Identifier: MIT
#include "quadcert/control/target_angles.h"

#include "quadcert/core/error.h"

namespace qc {

TargetAngleForm parse_target_angle_form(const std::string& name) {
  if (name == "exact") return TargetAngleForm::kExact;
  if (name == "printed") return TargetAngleForm::kPrinted;
  throw InvalidInput("target_angle_form = \"" + name + "\": must be one of \"exact\", \"printed\"");
}

std::string to_string(TargetAngleForm form) {
  return form == TargetAngleForm::kExact ? "exact" : "printed";
}

}  // namespace qc
