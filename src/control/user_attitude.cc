// SPDX-License-Identifier: MIT
#include "quadcert/control/user_attitude.h"

#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

UserAttitude::UserAttitude(std::unique_ptr<UserAttitudeController> controller)
    : c_(std::move(controller)) {
  if (!c_) throw InvalidInput("user controller: null (the factory returned no controller)");
}

UserAttitude::UserAttitude(const UserAttitude& other) : UserAttitude(other.c_->clone()) {}

UserAttitude& UserAttitude::operator=(const UserAttitude& other) {
  if (this != &other) *this = UserAttitude(other);
  return *this;
}

UserControllerFactory::UserControllerFactory(std::string name, Make make) : name_(std::move(name)) {
  if (!make) throw InvalidInput("user controller \"" + name_ + "\": the factory is empty");
  make_ = std::make_shared<const Make>(std::move(make));
}

UserAttitude UserControllerFactory::make(double sample_period_s) const {
  if (!make_) {
    throw InvalidInput(
        "attitude.controller = \"user\": no user controller factory (ClosedLoopSetup::"
        "user_controller, qc::set_user_controller)");
  }
  if (!std::isfinite(sample_period_s) || sample_period_s <= 0.0) {
    throw InvalidInput("sample_period_s = " + format_number(sample_period_s, "nan") +
                       ": must be finite and > 0 (user controller \"" + name_ + "\")");
  }
  std::unique_ptr<UserAttitudeController> c = (*make_)(sample_period_s);
  if (!c) {
    throw InvalidInput("user controller \"" + name_ + "\": the factory returned null");
  }
  return UserAttitude(std::move(c));
}

}  // namespace qc
