// SPDX-License-Identifier: MIT
#include "sim/run_metrics.h"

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

}  // namespace qc
