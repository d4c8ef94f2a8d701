// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Reference trajectories of §5: a circle x^d = x_c + a_x sin(ωt), y^d = y_c + a_y cos(ωt),
/// z^d constant. §5.1 is (x_c, a_x, y_c, a_y, ω, z^d) = (0, 5, 0, -5, 0.2, 5); §5.2 is
/// (5, 3, 5, 3, 0.1, 2) with ψ^d = 0.
///
/// Yaw target modes:
///  - "tangent": ψ^d = atan2(y^d, x^d) + π/2, unwrapped along time (continuous). Default.
///  - "tangent-printed": ψ^d = atan(y^d/x^d) + π/2 exactly as printed in §5.1; it jumps by π
///    each time x^d crosses zero (erratum E3).
///  - "constant": ψ^d = yaw_rad.

#include <string>

#include "quadcert/control/flight_controller.h"

namespace qc {

enum class YawMode { kTangent, kTangentPrinted, kConstant };
YawMode parse_yaw_mode(const std::string& name);
std::string to_string(YawMode mode);

struct ReferenceParams {
  double x_center_m = 0.0;
  double x_amplitude_m = 5.0;
  double y_center_m = 0.0;
  double y_amplitude_m = -5.0;
  double z_m = 5.0;
  double angular_rate_rad_s = 0.2;  ///< ω [rad/s]
  YawMode yaw_mode = YawMode::kTangent;
  double yaw_rad = 0.0;  ///< ψ^d for yaw_mode = constant [rad]
  void validate(const std::string& prefix = "reference") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const ReferenceParams&) const = default;
};

/// Produces the reference at increasing sample times (stateful only for yaw unwrapping).
class ReferenceGenerator {
 public:
  explicit ReferenceGenerator(const ReferenceParams& params);
  void reset();
  /// The reference at time t [s]; calls must come in increasing t for "tangent" yaw.
  FlightReference at(double t_s);

 private:
  ReferenceParams params_;
  bool has_previous_yaw_ = false;
  double previous_yaw_rad_ = 0.0;
};

}  // namespace qc
