// SPDX-License-Identifier: MIT
#include "report/compare_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "control/attitude.h"
#include "core/format.h"
#include "report/atomic_file.h"

namespace qc {

namespace {

/// Significant digits in the Markdown table: enough to tell 0.0199 from 0.0201.
constexpr int kTableDigits = 4;

struct Row {
  std::string name;
  std::string unit;
  double adrc;
  double pid;
};

std::vector<Row> metric_rows(const SimulationResult& a, const SimulationResult& p) {
  const SimulationMetrics& ma = a.metrics;
  const SimulationMetrics& mp = p.metrics;
  std::vector<Row> rows = {
      {"position_error_at_3s", "m", ma.position_error_at_3s_m, mp.position_error_at_3s_m},
      {"max_position_error_after_3s", "m", ma.max_position_error_after_3s_m,
       mp.max_position_error_after_3s_m},
      {"max_xy_axis_error_after_3s", "m", ma.max_xy_axis_error_after_3s_m,
       mp.max_xy_axis_error_after_3s_m},
      {"rms_position_error_after_10s", "m", ma.rms_position_error_after_10s_m,
       mp.rms_position_error_after_10s_m},
      {"rms_accel_error (after 3 s)", "m/s^2", ma.rms_accel_error_m_s2, mp.rms_accel_error_m_s2},
      {"max_tilt", "deg", ma.max_tilt_deg, mp.max_tilt_deg},
      {"max_target_tilt", "deg", ma.max_target_tilt_deg, mp.max_target_tilt_deg},
      {"min_vertical_accel_command (tau3 + g)", "m/s^2", ma.min_vertical_accel_command_m_s2,
       mp.min_vertical_accel_command_m_s2},
      {"rotor_saturation_fraction", "-", ma.rotor_saturation_fraction,
       mp.rotor_saturation_fraction},
  };
  for (int i = 0; i < 3; ++i) {
    const std::string ax = axis_name(i);
    rows.push_back({ax + " rms_angle_error (after 3 s)", "rad", ma.rms_angle_error_rad[i],
                    mp.rms_angle_error_rad[i]});
    rows.push_back({ax + " rms_eso_error (after 1 s)", "rad/s^2", ma.rms_eso_error_after_1s[i],
                    mp.rms_eso_error_after_1s[i]});
    rows.push_back({ax + " max_abs_f", "rad/s^2", ma.max_abs_f[i], mp.max_abs_f[i]});
    rows.push_back({ax + " rms_torque", "N m", ma.rms_torque_Nm[i], mp.rms_torque_Nm[i]});
  }
  rows.push_back({"simulated", "s", a.simulated_s, p.simulated_s});
  rows.push_back({"wall_time", "s", a.wall_time_s, p.wall_time_s});
  return rows;
}

std::string cell(double v) { return format_significant(v, kTableDigits); }

std::string ratio(double a, double p) {
  if (!std::isfinite(a) || !std::isfinite(p) || p == 0.0) return "n/a";
  return cell(a / p);
}

std::string diverged_cell(const SimulationResult& r) {
  if (!r.diverged) return "no";
  return "yes, at " + cell(r.diverged_at_s) + " s: " + r.diverged_reason;
}

bool same_gains(const OuterLoopGains& a, const OuterLoopGains& b) {
  return a.kp == b.kp && a.td == b.td;
}

bool same_pid(const PidAxisParams& a, const PidAxisParams& b) {
  return same_gains(a.angle, b.angle) && a.rate_kp == b.rate_kp && a.rate_ki == b.rate_ki &&
         a.rate_kd == b.rate_kd;
}

std::string gains_section(const Scenario& s) {
  std::ostringstream md;
  const auto defaults = default_pid_params();
  bool all_default = true;
  bool angle_identical = true;
  for (int i = 0; i < 3; ++i) {
    all_default = all_default && same_pid(s.pid[i], defaults[i]);
    angle_identical = angle_identical && same_gains(s.pid[i].angle, s.adrc[i].outer);
  }
  md << "## PID baseline gains\n\n"
     << "| axis | angle kp [1/s] | angle T_D [s] | rate kp [N m s/rad] | rate ki [N m/rad] | "
        "rate kd [N m s^2/rad] | ADRC outer kp | ADRC outer T_D |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (int i = 0; i < 3; ++i) {
    md << "| " << axis_name(i) << " | " << cell(s.pid[i].angle.kp) << " | "
       << cell(s.pid[i].angle.td) << " | " << cell(s.pid[i].rate_kp) << " | "
       << cell(s.pid[i].rate_ki) << " | " << cell(s.pid[i].rate_kd) << " | "
       << cell(s.adrc[i].outer.kp) << " | " << cell(s.adrc[i].outer.td) << " |\n";
  }
  md << "\n";
  if (all_default) {
    md << "These are the project's defaults (`qc::default_pid_params()`); the paper gives no PID "
          "gains. ";
  } else {
    md << "These come from the scenario's `pid` section and differ from the project's defaults "
          "(`qc::default_pid_params()`). ";
  }
  const std::array<double, 3> adrc_rise_s = adrc_rate_rise_times_s();
  md << "The defaults were tuned as follows (`qc::default_pid_params`, src/control/attitude.cc): "
        "for the rate plant I·ω' = M a proportional rate gain K gives a first-order loop with "
        "10-90 % rise time ln(9)·I/K; rate kp = K = ln(9)·I/t_r with I the vehicle's nominal "
        "moment of inertia about the axis (`vehicle.inertia_*_kg_m2`: "
     << cell(s.vehicle.inertia_kg_m2[0]) << ", " << cell(s.vehicle.inertia_kg_m2[1]) << ", "
     << cell(s.vehicle.inertia_kg_m2[2])
     << " kg m^2) and t_r the rise time of the ADRC inner loop (Table 2 gains, exact-b0 plant) "
        "on an undisturbed 1 rad/s rate step ("
     << cell(adrc_rise_s[kRoll]) << " s roll, " << cell(adrc_rise_s[kPitch]) << " s pitch, "
     << cell(adrc_rise_s[kYaw])
     << " s yaw), so that the two inner loops are equally fast; the integral gain puts the PI "
        "corner "
     << cell(kPidIntegralCornerRatio) << " times below the loop bandwidth K/I (rate ki = kp·(kp/I)/"
     << cell(kPidIntegralCornerRatio) << "), and kd = 0.\n\n";
  if (angle_identical) {
    md << "The angle loops are identical: both controllers use the PD outer loop (24) with the "
          "Table 2 gains p and d of the scenario's `adrc` section; only the inner rate loop "
          "differs (ADRC: ESO (16)-(17) + NLSEF (20); PID: rate PID giving torque).\n";
  } else {
    md << "NOTE: the angle loops are NOT identical: the scenario's `pid` angle gains differ from "
          "its `adrc` outer-loop gains, so the comparison mixes outer- and inner-loop effects.\n";
  }
  return md.str();
}

}  // namespace

CompareReport make_compare_report(const Scenario& scenario, const SimulationResult& adrc,
                                  const SimulationResult& pid, const Json& adrc_summary,
                                  const Json& pid_summary) {
  CompareReport report;
  report.claim = compare_claim(adrc, pid);
  std::ostringstream md;
  md << "# ADRC against the dual closed-loop PID baseline (paper 5.2)\n\n"
     << "Scenario `" << scenario.name << "`, T = " << scenario.sample_period_s << " s, duration "
     << scenario.duration_s
     << " s. Both runs use the same scenario: the same reference, initial "
        "state, plant (mismatch included) and disturbances with seed "
     << scenario.disturbance.seed << "; only the attitude controller differs.\n\n"
     << "## Claim\n\n"
     << "- **" << report.claim.id << "**: " << to_string(report.claim.verdict) << ". "
     << report.claim.statement << ". " << report.claim.detail << ".\n\n"
     << "## Metrics\n\n"
     << "| metric | unit | ADRC | PID | ratio ADRC/PID |\n|---|---|---|---|---|\n"
     << "| diverged | - | " << diverged_cell(adrc) << " | " << diverged_cell(pid) << " | |\n";
  for (const auto& r : metric_rows(adrc, pid)) {
    md << "| " << r.name << " | " << r.unit << " | " << cell(r.adrc) << " | " << cell(r.pid)
       << " | " << ratio(r.adrc, r.pid) << " |\n";
  }
  md << "\nn/a: not defined (the PID baseline has no ESO; a run too short for the metric's "
        "window; a ratio with a zero or undefined denominator).\n\n"
     << gains_section(scenario) << "\n"
     << "Each run's files (trajectory.csv, summary.json, figures) are in adrc/ and pid/.\n";
  report.markdown = md.str();

  Json j;
  j["scenario"] = scenario.name;
  j["claim"] = claim_to_json(report.claim);
  j["adrc"] = adrc_summary;
  j["pid"] = pid_summary;
  report.json = j;
  return report;
}

CompareReport write_compare_report(const std::filesystem::path& out_dir, const Scenario& scenario,
                                   const SimulationResult& adrc, const SimulationResult& pid,
                                   const Json& adrc_summary, const Json& pid_summary) {
  CompareReport report = make_compare_report(scenario, adrc, pid, adrc_summary, pid_summary);
  write_file_atomic(out_dir / "compare.md", report.markdown);
  write_file_atomic(out_dir / "compare.json", summary_json_text(report.json));
  return report;
}

}  // namespace qc
