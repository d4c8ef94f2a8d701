// SPDX-License-Identifier: MIT
#include "model/rotors.h"

#include <algorithm>
#include <cmath>

namespace qc {

std::array<double, 4> speed_sq_from_wrench(const RotorParams& r, const Wrench<double>& cmd) {
  const double s = cmd.thrust_N / r.thrust_coeff_N_s2;                         // Σ w
  const double a = cmd.torque_Nm[0] / (r.arm_length_m * r.thrust_coeff_N_s2);  // w4 - w2
  const double b = cmd.torque_Nm[1] / (r.arm_length_m * r.thrust_coeff_N_s2);  // w3 - w1
  const double c = cmd.torque_Nm[2] / r.drag_coeff_N_m_s2;                     // -w1+w2-w3+w4
  const double odd = 0.5 * (s - c);                                            // w1 + w3
  const double even = 0.5 * (s + c);                                           // w2 + w4
  return {0.5 * (odd - b), 0.5 * (even - a), 0.5 * (odd + b), 0.5 * (even + a)};
}

Allocation allocate(const RotorParams& r, const Wrench<double>& cmd) {
  const std::array<double, 4> w_cmd = speed_sq_from_wrench(r, cmd);
  const double w_max = r.max_speed_rad_s * r.max_speed_rad_s;
  Allocation out;
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) {
    // A NaN command stays NaN so that the simulator's divergence check sees it.
    w[i] = std::isnan(w_cmd[i]) ? w_cmd[i] : std::clamp(w_cmd[i], 0.0, w_max);
    if (w[i] != w_cmd[i]) out.saturated = true;
    out.speed_rad_s[i] = std::sqrt(w[i]);
  }
  out.applied = wrench_from_speed_sq(r, w);
  const auto& o = out.speed_rad_s;
  out.gyro_speed_rad_s = -o[0] + o[1] - o[2] + o[3];
  return out;
}

}  // namespace qc
