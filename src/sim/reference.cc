// SPDX-License-Identifier: MIT
#include "quadcert/sim/reference.h"

#include <cmath>

#include "quadcert/core/angles.h"
#include "quadcert/core/error.h"

namespace qc {

YawMode parse_yaw_mode(const std::string& name) {
  if (name == "tangent") return YawMode::kTangent;
  if (name == "tangent-printed") return YawMode::kTangentPrinted;
  if (name == "constant") return YawMode::kConstant;
  throw InvalidInput("reference.yaw_mode = \"" + name +
                     "\": must be one of \"tangent\", \"tangent-printed\", \"constant\"");
}

std::string to_string(YawMode mode) {
  switch (mode) {
    case YawMode::kTangent:
      return "tangent";
    case YawMode::kTangentPrinted:
      return "tangent-printed";
    case YawMode::kConstant:
      return "constant";
  }
  return "tangent";
}

void ReferenceParams::validate(const std::string& prefix) const {
  require_finite(prefix + ".x_center_m", x_center_m);
  require_finite(prefix + ".x_amplitude_m", x_amplitude_m);
  require_finite(prefix + ".y_center_m", y_center_m);
  require_finite(prefix + ".y_amplitude_m", y_amplitude_m);
  require_finite(prefix + ".z_m", z_m);
  require_finite(prefix + ".angular_rate_rad_s", angular_rate_rad_s);
  require_finite(prefix + ".yaw_rad", yaw_rad);
}

ReferenceGenerator::ReferenceGenerator(const ReferenceParams& params) : params_(params) {
  params_.validate();
}

void ReferenceGenerator::reset() {
  has_previous_yaw_ = false;
  previous_yaw_rad_ = 0.0;
}

FlightReference ReferenceGenerator::at(double t_s) {
  const auto& p = params_;
  const double w = p.angular_rate_rad_s;
  const double s = std::sin(w * t_s), c = std::cos(w * t_s);
  FlightReference r;
  r.position_m = {p.x_center_m + p.x_amplitude_m * s, p.y_center_m + p.y_amplitude_m * c, p.z_m};
  r.velocity_m_s = {p.x_amplitude_m * w * c, -p.y_amplitude_m * w * s, 0.0};
  r.accel_m_s2 = {-p.x_amplitude_m * w * w * s, -p.y_amplitude_m * w * w * c, 0.0};
  const double xd = r.position_m[0], yd = r.position_m[1];
  switch (p.yaw_mode) {
    case YawMode::kConstant:
      r.yaw_rad = p.yaw_rad;
      break;
    case YawMode::kTangentPrinted:
      // atan(y/x) + π/2 as printed; at x = 0 exactly, atan(±inf) = ±π/2.
      r.yaw_rad = std::atan(yd / xd) + 0.5 * kPi;
      if (xd == 0.0 && yd == 0.0) r.yaw_rad = 0.5 * kPi;
      break;
    case YawMode::kTangent: {
      const double raw = std::atan2(yd, xd) + 0.5 * kPi;
      r.yaw_rad = has_previous_yaw_ ? unwrap_near(raw, previous_yaw_rad_) : wrap_to_pi(raw);
      break;
    }
  }
  has_previous_yaw_ = true;
  previous_yaw_rad_ = r.yaw_rad;
  return r;
}

}  // namespace qc
