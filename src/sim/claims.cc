// SPDX-License-Identifier: MIT
#include "quadcert/sim/claims.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "quadcert/core/format.h"

namespace qc {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Significant digits of the numbers in a claim's detail text.
constexpr int kDetailDigits = 6;

std::string num(double v) { return format_significant(v, kDetailDigits, "nan"); }

}  // namespace

std::optional<bool> Claim::holds() const {
  if (verdict_shows_claim(verdict)) return true;
  if (verdict_refutes_claim(verdict)) return false;
  return std::nullopt;
}

Claim position_error_claim(const SimulationResult& result) {
  Claim c;
  c.id = "sim.position-error-after-3s";
  c.statement =
      "Paper 5.1: the position error (x~1, y~1) is no more than 0.02 m after 3 s (Figure 3b, 3d)";
  c.value = result.metrics.max_xy_axis_error_after_3s_m;
  c.threshold = kPaperPositionErrorBoundM;
  c.threshold_name = "the paper's 0.02 m (5.1)";
  c.unit = "m";
  if (result.diverged) {
    c.verdict = Verdict::kViolated;
    c.detail = "the run diverged at t = " + num(result.diverged_at_s) + " s (" +
               result.diverged_reason + ")";
    if (std::isfinite(c.value))
      c.detail += "; max(|x~1|, |y~1|) after 3 s before that: " + num(c.value) + " m";
    return c;
  }
  if (result.simulated_s < kPaperPositionClaimStartS || !std::isfinite(c.value)) {
    c.verdict = Verdict::kNotJudged;
    c.detail = "the run lasted " + num(result.simulated_s) + " s: no sample at or after 3 s";
    c.reason = c.detail;
    return c;
  }
  c.verdict = c.value <= c.threshold ? Verdict::kHolds : Verdict::kViolated;
  if (c.verdict == Verdict::kHolds) c.margin = c.threshold - c.value;
  c.detail = "max over t >= 3 s of max(|x - x^d|, |y - y^d|) = " + num(c.value) + " m " +
             (c.verdict == Verdict::kHolds ? "<=" : ">") + " 0.02 m";
  return c;
}

Claim fully_actuated_claim(const SimulationResult& result) {
  Claim c;
  c.id = "sim.fully-actuated";
  c.statement =
      "Paper after (12): the under-actuated case phi^d = theta^d = pi/2 could be circumvented "
      "(target tilt below 90 deg and tau3 + g > 0 along the run)";
  c.value = result.metrics.max_target_tilt_deg;
  c.threshold = kUnderActuatedTiltDeg;
  c.threshold_name = "the under-actuated tilt phi^d = theta^d = pi/2 (after (12))";
  c.unit = "deg";
  const double min_vertical = result.metrics.min_vertical_accel_command_m_s2;
  if (result.metrics.samples == 0) {
    c.verdict = Verdict::kNotJudged;
    c.value = kNaN;
    c.detail = "the run has no samples";
    c.reason = c.detail;
    return c;
  }
  const bool ok = c.value < c.threshold && min_vertical > 0.0;
  c.verdict = ok ? Verdict::kHolds : Verdict::kViolated;
  if (ok) c.margin = c.threshold - c.value;
  c.detail = "max target tilt " + num(c.value) + " deg (" + (c.value < c.threshold ? "<" : ">=") +
             " 90), min(tau3 + g) = " + num(min_vertical) + " m/s^2 (" +
             (min_vertical > 0.0 ? ">" : "<=") + " 0), over " +
             std::to_string(result.metrics.samples) + " samples";
  if (result.diverged) {
    c.detail += ", up to the divergence at t = " + num(result.diverged_at_s) + " s";
  }
  return c;
}

std::vector<Claim> single_run_claims(const SimulationResult& result) {
  return {position_error_claim(result), fully_actuated_claim(result)};
}

Claim compare_claim(const SimulationResult& adrc, const SimulationResult& pid) {
  Claim c;
  c.id = "compare.adrc-position-error-below-pid";
  c.statement =
      "Paper 5.2: the x and y position errors based on the proposed methodology (ADRC) are less "
      "than those based on the dual closed-loop PID attitude controller (Figures 9 and 12)";
  c.threshold = 1.0;
  c.threshold_name = "ratio 1 (ADRC's errors below PID's)";
  c.unit = "ratio ADRC/PID of max_xy_axis_error_after_3s_m";
  const double a_max = adrc.metrics.max_xy_axis_error_after_3s_m;
  const double p_max = pid.metrics.max_xy_axis_error_after_3s_m;
  const double a_rms = adrc.metrics.rms_position_error_after_10s_m;
  const double p_rms = pid.metrics.rms_position_error_after_10s_m;
  c.value = (std::isfinite(a_max) && std::isfinite(p_max) && p_max > 0.0) ? a_max / p_max : kNaN;
  const std::string numbers = "max_xy_axis_error_after_3s_m ADRC " + num(a_max) + " vs PID " +
                              num(p_max) + "; rms_position_error_after_10s_m ADRC " + num(a_rms) +
                              " vs PID " + num(p_rms);
  if (adrc.diverged) {
    c.verdict = Verdict::kViolated;
    c.detail = "the ADRC run diverged at t = " + num(adrc.diverged_at_s) + " s (" +
               adrc.diverged_reason + ")" +
               (pid.diverged ? "; the PID run diverged too" : "; the PID run did not");
    return c;
  }
  const bool adrc_defined = std::isfinite(a_max) && std::isfinite(a_rms);
  if (pid.diverged) {
    c.verdict = adrc_defined ? Verdict::kHolds : Verdict::kNotJudged;
    if (!adrc_defined) c.reason = "the ADRC run is too short to measure its errors";
    c.detail = "the PID run diverged at t = " + num(pid.diverged_at_s) + " s (" +
               pid.diverged_reason + ") and the ADRC run did not" +
               (adrc_defined ? "" : ", but the ADRC run is too short to measure its errors") +
               "; " + numbers;
    return c;
  }
  if (!adrc_defined || !std::isfinite(p_max) || !std::isfinite(p_rms)) {
    c.verdict = Verdict::kNotJudged;
    c.detail = "a metric is undefined (the runs must last beyond 10 s): " + numbers;
    c.reason = "a metric is undefined (the runs must last beyond 10 s)";
    return c;
  }
  const bool ok = a_max < p_max && a_rms < p_rms;
  c.verdict = ok ? Verdict::kHolds : Verdict::kViolated;
  if (ok) c.margin = c.threshold - c.value;
  c.detail = numbers + (ok ? ": ADRC lower on both" : ": ADRC not lower on both");
  return c;
}

}  // namespace qc
