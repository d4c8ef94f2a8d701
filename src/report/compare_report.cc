// SPDX-License-Identifier: MIT
#include "quadcert/report/compare_report.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/control/rate_step_response.h"
#include "quadcert/core/format.h"
#include "quadcert/report/atomic_file.h"

namespace qc {

namespace {

/// Significant digits in the Markdown table: enough to tell 0.0199 from 0.0201.
constexpr int kTableDigits = 4;
/// Amplitude of the rate step of the Inner-loop speed table [rad/s] (that of the tuning).
constexpr double kRateStepRadS = 1.0;
/// Longest rate-step response simulated for a rise time [s]: the slowest default loop (yaw,
/// about 0.4 s) ten times over.
constexpr double kRiseHorizonS = 5.0;
/// Two rise times within this fraction of each other are "equally fast", the tolerance of the
/// tuning's own check (AttitudeTest.PidRiseTimeWithin20PercentOfAdrc): the PI zero (corner
/// kPidIntegralCornerRatio below the loop bandwidth) shortens the PID's rise time by about
/// 10 % (0.076 s against the 0.084 s of its proportional part on the paper's roll axis).
constexpr double kEquallyFastTolerance = 0.2;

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

/// A rate loop's measured speed: rise time on the rate-step plant of inertia I at period T.
double rise_time_s(const std::function<double(double, double)>& controller, double inertia,
                   double sample_period_s) {
  RateStepOptions o;
  o.inertia_kg_m2 = inertia;
  o.sample_period_s = sample_period_s;
  o.horizon_s = kRiseHorizonS;
  o.step_rad_s = kRateStepRadS;
  return rate_step_response(controller, o).rise_time_s;
}

/// "Inner-loop speed": both rate loops of the scenario, with the gains printed, on the same
/// undisturbed plant, and the words that compare them derived from the two rise times.
std::string speed_section(const Scenario& s) {
  std::ostringstream md;
  md << "## Inner-loop speed\n\n"
     << "10-90 % rise time of each rate loop on an undisturbed " << cell(kRateStepRadS)
     << " rad/s rate step of the single-axis plant I·ω' = M with the vehicle's nominal inertia "
        "I, sampled at the scenario's T = "
     << cell(s.sample_period_s) << " s (`qc::rate_step_response`, at most " << cell(kRiseHorizonS)
     << " s), with the PID gains above and these ADRC inner-loop gains (`attitude.*`):\n\n"
     << "| axis | I [kg m^2] | ADRC b0 | ADRC beta1 | ADRC beta2 | ADRC alpha1 | PID rate kp | "
        "PID rate ki | ADRC rise [s] | PID rise [s] | PID/ADRC |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream words;
  for (int i = 0; i < 3; ++i) {
    const double inertia = s.vehicle.inertia_kg_m2[std::size_t(i)];
    AdrcAxisController adrc(s.adrc[std::size_t(i)], s.sample_period_s, i == kYaw);
    PidAxisController pid(s.pid[std::size_t(i)], s.sample_period_s, i == kYaw);
    const double ta =
        rise_time_s([&adrc](double v, double w) { return adrc.step_rate(v, w).torque_Nm; }, inertia,
                    s.sample_period_s);
    const double tp =
        rise_time_s([&pid](double v, double w) { return pid.step_rate(v, w).torque_Nm; }, inertia,
                    s.sample_period_s);
    const double r = tp / ta;
    const auto& a = s.adrc[std::size_t(i)];
    md << "| " << axis_name(i) << " | " << cell(inertia) << " | " << cell(a.eso.b0) << " | "
       << cell(a.eso.beta1) << " | " << cell(a.eso.beta2) << " | " << cell(a.nlsef.alpha1) << " | "
       << cell(s.pid[std::size_t(i)].rate_kp) << " | " << cell(s.pid[std::size_t(i)].rate_ki)
       << " | " << cell(ta) << " | " << cell(tp) << " | "
       << (std::isfinite(r) ? cell(r) : std::string("n/a")) << " |\n";
    words << "- " << axis_name(i) << ": ";
    if (!std::isfinite(ta) || !std::isfinite(tp)) {
      words << "the " << (std::isfinite(ta) ? "PID" : "ADRC") << " rate loop does not reach 90 % "
            << "of the step within " << cell(kRiseHorizonS) << " s";
      if (!std::isfinite(ta) && !std::isfinite(tp)) words << " (neither does the PID's)";
      words << "; no speed to compare.\n";
    } else if (std::abs(r - 1.0) <= kEquallyFastTolerance) {
      words << "the two inner loops are equally fast (rise times within "
            << cell(100 * kEquallyFastTolerance) << " % of each other).\n";
    } else if (r > 1.0) {
      words << "the ADRC inner loop is faster: the PID's rise time is " << cell(r)
            << " times the ADRC's.\n";
    } else {
      words << "the PID inner loop is faster: the ADRC's rise time is " << cell(1.0 / r)
            << " times the PID's.\n";
    }
  }
  md << "\n" << words.str();
  return md.str();
}

std::string gains_section(const Scenario& s) {
  std::ostringstream md;
  const auto defaults = pid_tuning_for_inertia(s.vehicle);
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
    md << "These are the project's defaults (`qc::default_pid_params()`'s tuning for the "
          "scenario's inertia, `qc::pid_tuning_for_inertia`); the paper gives no PID gains. ";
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
     << " s yaw), so that on that plant the PID rate loop rises as fast as the ADRC's (how "
        "fast this scenario's two loops are: Inner-loop speed, below); the integral gain puts "
        "the PI corner "
     << cell(kPidIntegralCornerRatio) << " times below the loop bandwidth K/I (rate ki = kp·(kp/I)/"
     << cell(kPidIntegralCornerRatio) << "), and kd = 0.\n\n"
     << speed_section(s) << "\n";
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

std::array<PidAxisParams, 3> pid_tuning_for_inertia(const VehicleParams& vehicle) {
  // default_pid_params(vehicle) would measure t_r on the plant of `vehicle` (b0 mismatched
  // when I != 1/b0); the rule of compare.md is t_r of the exact-b0 plant.
  std::array<PidAxisParams, 3> p = default_pid_params();
  const std::array<double, 3> rise_s = adrc_rate_rise_times_s();
  for (std::size_t i = 0; i < 3; ++i) {
    const double inertia = vehicle.inertia_kg_m2[i];
    p[i].rate_kp = std::log(9.0) * inertia / rise_s[i];
    p[i].rate_ki = p[i].rate_kp * (p[i].rate_kp / inertia) / kPidIntegralCornerRatio;
    p[i].rate_kd = 0.0;
  }
  return p;
}

std::array<PidAxisParams, 3> pid_baseline_for(const Scenario& scenario) {
  const auto nominal = default_pid_params();
  const auto tuned = pid_tuning_for_inertia(scenario.vehicle);
  std::array<PidAxisParams, 3> p = scenario.pid;
  for (std::size_t i = 0; i < 3; ++i) {
    if (same_pid(p[i], nominal[i])) p[i] = tuned[i];
  }
  return p;
}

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
