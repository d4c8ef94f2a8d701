// SPDX-License-Identifier: MIT
#include "quadcert/sim/run_metrics.h"

#include "quadcert/control/attitude.h"

namespace qc {

std::vector<std::pair<std::string, double>> run_metrics(const SimulationResult& result) {
  const SimulationMetrics& m = result.metrics;
  return {{"position_error_at_3s_m", m.position_error_at_3s_m},
          {"max_position_error_after_3s_m", m.max_position_error_after_3s_m},
          {"max_xy_axis_error_after_3s_m", m.max_xy_axis_error_after_3s_m},
          {"rms_position_error_after_10s_m", m.rms_position_error_after_10s_m},
          {"rms_accel_error_m_s2", m.rms_accel_error_m_s2},
          {"max_tilt_deg", m.max_tilt_deg},
          {"max_target_tilt_deg", m.max_target_tilt_deg},
          {"min_vertical_accel_command_m_s2", m.min_vertical_accel_command_m_s2},
          {"rotor_saturation_fraction", m.rotor_saturation_fraction}};
}

std::vector<std::pair<std::string, double>> axis_run_metrics(const SimulationResult& result) {
  const SimulationMetrics& m = result.metrics;
  std::vector<std::pair<std::string, double>> out;
  for (int i = 0; i < 3; ++i) {
    const std::string a = std::string("axes.") + axis_name(i) + ".";
    const auto k = std::size_t(i);
    out.emplace_back(a + "rms_angle_error_rad", m.rms_angle_error_rad[k]);
    out.emplace_back(a + "rms_eso_error_after_1s", m.rms_eso_error_after_1s[k]);
    out.emplace_back(a + "max_abs_f", m.max_abs_f[k]);
    out.emplace_back(a + "rms_torque_Nm", m.rms_torque_Nm[k]);
  }
  return out;
}

}  // namespace qc
