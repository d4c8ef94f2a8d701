// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/lyapunov_options.h"

#include <array>
#include <cmath>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"

namespace qc {

void LyapunovBoxes::validate() const {
  error_e1.validate("--box error.e1");
  error_e2.validate("--box error.e2");
  inner_x1.validate("--box inner.x1");
  inner_f0.validate("--box inner.f0");
  inner_omega_amplitude.validate("--box inner.omega_amplitude");
  inner_omega_frequency.validate("--box inner.omega_frequency");
  require(inner_omega_frequency.lo > 0.0, "--box inner.omega_frequency.lo",
          inner_omega_frequency.lo, "> 0");
  inner_v_amplitude.validate("--box inner.v_amplitude");
  inner_v_frequency.validate("--box inner.v_frequency");
  require(inner_v_frequency.lo >= 0.0, "--box inner.v_frequency.lo", inner_v_frequency.lo, ">= 0");
  inner_b_scale.validate("--box inner.b_scale");
  require(inner_b_scale.lo > 0.0, "--box inner.b_scale.lo", inner_b_scale.lo, "> 0");
  closed_position.validate("--box closed.position");
  closed_velocity.validate("--box closed.velocity");
  closed_angle.validate("--box closed.angle");
  closed_rate.validate("--box closed.rate");
}

std::vector<std::string> LyapunovBoxes::names() {
  return {"error.e1",
          "error.e2",
          "inner.x1",
          "inner.f0",
          "inner.omega_amplitude",
          "inner.omega_frequency",
          "inner.v_amplitude",
          "inner.v_frequency",
          "inner.b_scale",
          "closed.position",
          "closed.velocity",
          "closed.angle",
          "closed.rate"};
}

namespace {

/// The boxes of `b` in names() order (the one list of LyapunovBoxes' members).
template <class Boxes>
auto box_members(Boxes& b) {
  return std::array{&b.error_e1,
                    &b.error_e2,
                    &b.inner_x1,
                    &b.inner_f0,
                    &b.inner_omega_amplitude,
                    &b.inner_omega_frequency,
                    &b.inner_v_amplitude,
                    &b.inner_v_frequency,
                    &b.inner_b_scale,
                    &b.closed_position,
                    &b.closed_velocity,
                    &b.closed_angle,
                    &b.closed_rate};
}

}  // namespace

void LyapunovBoxes::set(const std::string& name, double lo, double hi) {
  const auto boxes = box_members(*this);
  const auto all = names();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i] == name) {
      *boxes[i] = {lo, hi};
      return;
    }
  }
  std::string known;
  for (const auto& n : all) known += " " + n;
  throw InvalidInput("--box " + name + ": unknown box; known:" + known);
}

TrajectorySelection parse_trajectory_selection(const std::string& name) {
  if (name == "ideal") return TrajectorySelection::kIdeal;
  if (name == "closed-loop") return TrajectorySelection::kClosedLoop;
  if (name == "all") return TrajectorySelection::kAll;
  throw InvalidInput("--trajectory = " + name + ": must be ideal, closed-loop or all");
}

std::string to_string(TrajectorySelection s) {
  switch (s) {
    case TrajectorySelection::kIdeal:
      return "ideal";
    case TrajectorySelection::kClosedLoop:
      return "closed-loop";
    default:
      return "all";
  }
}

void LyapunovCheckOptions::validate() const {
  require(samples >= 1, "--samples", samples, "an integer >= 1");
  require(closed_loop_samples >= 1, "--closed-loop-samples", closed_loop_samples,
          "an integer >= 1");
  require_positive("--horizon (error system)", error_horizon_s);
  require_positive("--horizon (inner loop)", inner_horizon_s);
  require_positive("--horizon (closed loop)", closed_horizon_s);
  require(std::isfinite(error_step_s) && error_step_s >= 0.0, "--step", error_step_s,
          "finite and >= 0 (0: the scenario's T)");
  require_finite("--accel-perturbation", accel_perturbation);
  require_positive("--origin-radius", origin_radius);
  require_positive("--closed-loop-radius", closed_loop_radius);
  require_positive("--zeta0", zeta0);
  require(worst_case.budget > 0, "--worst-case-budget", worst_case.budget, "an integer > 0");
  require_positive("--ideal-attitude-tolerance", ideal_attitude_tolerance);
  require_non_negative("inner_settle_s", inner_settle_s);
  require_non_negative("closed_settle_s", closed_settle_s);
  require(inner_settle_s < inner_horizon_s, "inner_settle_s", inner_settle_s,
          "< the inner-loop horizon");
  require(omega_components >= 1, "omega_components", omega_components, ">= 1");
  require(threads >= 0, "--threads", threads, ">= 0");
  require(heat_map_stride >= 1, "heat_map_stride", heat_map_stride, ">= 1");
  boxes.validate();
}

namespace {

const std::string& option_name(const LyapunovOptionNames& names, const std::string& key) {
  const auto it = names.find(key);
  return it == names.end() ? key : it->second;
}

}  // namespace

void check_lyapunov_sample_counts(long samples, long closed_loop_samples,
                                  const LyapunovOptionNames& names) {
  require(samples <= kLyapunovMaxSamples, option_name(names, "samples"), samples,
          "at most " + std::to_string(kLyapunovMaxSamples) +
              " (6 idealised trajectories per sample: about 10 minutes on 2 cores, and the heat "
              "map keeps about 2.4 kB per sample)");
  require(closed_loop_samples <= kLyapunovMaxClosedLoopSamples,
          option_name(names, "closed_loop_samples"), closed_loop_samples,
          "at most " + std::to_string(kLyapunovMaxClosedLoopSamples) +
              " (one 10 s closed-loop run takes about 10 ms: 10^4 runs about a minute)");
}

void check_lyapunov_horizon(double horizon_s, const LyapunovOptionNames& names) {
  require(!(horizon_s > kLyapunovMaxHorizonS), option_name(names, "horizon"), horizon_s,
          "at most " + format_number(kLyapunovMaxHorizonS) +
              " s (10^6 steps of 1 ms per trajectory; the default horizons are 5-20 s)");
}

void check_lyapunov_total_work(const LyapunovCheckOptions& o, double sample_period_s,
                               const LyapunovOptionNames& names) {
  const double h = o.error_step_s > 0.0 ? o.error_step_s : sample_period_s;
  const double steps = (3.0 * double(o.samples) * (o.error_horizon_s + o.inner_horizon_s) +
                        double(o.closed_loop_samples) * o.closed_horizon_s) /
                       h;
  require(steps <= kLyapunovMaxTotalSteps, option_name(names, "total"),
          format_significant(steps, 3) + " steps",
          "at most " + format_significant(kLyapunovMaxTotalSteps, 3) +
              " RK4 steps in total ((3 samples (error horizon + inner horizon) + closed-loop "
              "samples x closed horizon) / T; about 10 minutes on 2 cores)");
}

void LyapunovCheckOptions::set_horizon(double horizon_s) {
  require_positive("--horizon", horizon_s);
  error_horizon_s = inner_horizon_s = closed_horizon_s = horizon_s;
  inner_settle_s = std::fmin(inner_settle_s, 0.5 * horizon_s);
  closed_settle_s = std::fmin(closed_settle_s, 0.5 * horizon_s);
}

void LyapunovBoxes::set_from_spec(const std::string& spec) {
  const auto eq = spec.find('=');
  const auto comma = spec.find(',', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || comma == std::string::npos) {
    throw InvalidInput("--box " + spec + ": must be NAME=LO,HI");
  }
  const auto number = [&spec](const std::string& text) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) {
      throw InvalidInput("--box " + spec + ": LO and HI must be numbers");
    }
    return v;
  };
  set(spec.substr(0, eq), number(spec.substr(eq + 1, comma - eq - 1)),
      number(spec.substr(comma + 1)));
}

std::vector<std::string> LyapunovBoxes::non_default_specs() const {
  const LyapunovBoxes d{};
  const auto mine = box_members(*this);
  const auto def = box_members(d);
  const auto all = names();
  std::vector<std::string> out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (mine[i]->lo != def[i]->lo || mine[i]->hi != def[i]->hi) {
      out.push_back(all[i] + "=" + format_number(mine[i]->lo) + "," + format_number(mine[i]->hi));
    }
  }
  return out;
}

std::string lyapunov_replay_command(const LyapunovInvocation& inv, const LyapunovCheckOptions& o,
                                    long index) {
  const LyapunovCheckOptions d{};
  std::string cmd = "quadcert lyapunov-check --scenario " + shell_quote(inv.scenario);
  for (const auto& s : inv.sets) cmd += " --set " + shell_quote(s);
  for (const auto& b : o.boxes.non_default_specs()) cmd += " --box " + shell_quote(b);
  cmd += " --samples " + std::to_string(o.samples) + " --closed-loop-samples " +
         std::to_string(o.closed_loop_samples) + " --seed " + std::to_string(o.seed) +
         " --sampler " + to_string(o.sampler);
  const bool one_horizon =
      o.error_horizon_s == o.inner_horizon_s && o.inner_horizon_s == o.closed_horizon_s;
  const bool default_horizons = o.error_horizon_s == d.error_horizon_s &&
                                o.inner_horizon_s == d.inner_horizon_s &&
                                o.closed_horizon_s == d.closed_horizon_s;
  if (one_horizon && !default_horizons) cmd += " --horizon " + format_number(o.error_horizon_s);
  if (o.zeta0 != d.zeta0) cmd += " --zeta0 " + format_number(o.zeta0);
  if (o.accel_perturbation != d.accel_perturbation)
    cmd += " --accel-perturbation " + format_number(o.accel_perturbation);
  if (o.ideal_attitude_tolerance != d.ideal_attitude_tolerance)
    cmd += " --ideal-attitude-tolerance " + format_number(o.ideal_attitude_tolerance);
  if (o.worst_case.enabled) {
    cmd += " --worst-case --worst-case-method " + shell_quote(o.worst_case.method) +
           " --worst-case-budget " + std::to_string(o.worst_case.budget);
  }
  cmd += " --out " + shell_quote(inv.out) + " --replay " + std::to_string(index);
  return cmd;
}

}  // namespace qc
