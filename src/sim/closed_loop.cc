// SPDX-License-Identifier: MIT
#include "quadcert/sim/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "quadcert/control/flight_controller.h"
#include "quadcert/core/angles.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/sincos.h"
#include "quadcert/model/plant.h"
#include "quadcert/sim/closed_loop_stepper.h"
#include "quadcert/sim/integrator.h"

namespace qc {

namespace {

/// Times at which the summary metrics start (the paper's "after 3 s"; the "after 10 s"
/// for the RMS; the ESO error after the initial transient of 1 s).
constexpr double kClaimStartS = 3.0;
constexpr double kRmsStartS = 10.0;
constexpr double kEsoSettleS = 1.0;
constexpr double kRadToDeg = 180.0 / kPi;

/// Accumulates the metrics over all samples.
class MetricsAccumulator {
 public:
  MetricsAccumulator(double sample_period_s, double gravity_m_s2)
      : period_s_(sample_period_s), gravity_m_s2_(gravity_m_s2) {}

  /// One sample; `accel_m_s2` is the plant's translational acceleration at the sample and
  /// `cos_tilt` = cos φ cos θ of its state (sample_cos_tilt).
  void add(const SampleRecord& r, const std::array<double, 3>& accel_m_s2, double cos_tilt) {
    auto& m = metrics_;
    ++m.samples;
    double e2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double e = r.state[kX + i] - r.ref_position_m[i];
      e2 += e * e;
    }
    const double e = std::sqrt(e2);
    // The 3 s sample is the first one at or after 3 s (within half a period).
    const bool after_3s = r.t_s >= kClaimStartS - 0.5 * period_s_;
    if (!have_3s_ && after_3s) {
      m.position_error_at_3s_m = e;
      have_3s_ = true;
    }
    if (after_3s) {
      m.max_position_error_after_3s_m = std::fmax(nan_to(m.max_position_error_after_3s_m), e);
      const double axis_err = std::fmax(std::abs(r.state[kX] - r.ref_position_m[0]),
                                        std::abs(r.state[kY] - r.ref_position_m[1]));
      m.max_xy_axis_error_after_3s_m = std::fmax(nan_to(m.max_xy_axis_error_after_3s_m), axis_err);
      ++n_after_3_;
      for (int i = 0; i < 3; ++i) {
        double d = r.target_angle_rad[i] - r.state[kPhi + i];
        if (i == kYaw) d = wrap_to_pi(d);  // as the yaw loop (24) sees it
        sum_angle2_[i] += d * d;
      }
      double accel_err2 = 0.0;
      for (int i = 0; i < 3; ++i) accel_err2 += square(accel_m_s2[i] - r.ref_accel_m_s2[i]);
      sum_accel2_ += accel_err2;
      ++n_accel_;
    }
    m.min_vertical_accel_command_m_s2 =
        std::fmin(m.min_vertical_accel_command_m_s2, r.virtual_accel[2] + gravity_m_s2_);
    if (r.t_s >= kRmsStartS - 0.5 * period_s_) {
      sum_e2_after_10_ += e2;
      ++n_after_10_;
    }
    // Tilt = acos(cosφ cosθ) is monotone in cosφ cosθ: track the minimum cosine, convert once.
    min_cos_tilt_ = std::fmin(min_cos_tilt_, cos_tilt);
    min_cos_target_tilt_ = std::fmin(min_cos_target_tilt_, sin_cos(r.target_angle_rad[0]).cos *
                                                               sin_cos(r.target_angle_rad[1]).cos);
    if (r.saturated) ++saturated_;
    for (int i = 0; i < 3; ++i) {
      m.max_abs_f[i] = std::fmax(m.max_abs_f[i], std::abs(r.f_true[i]));
      sum_torque2_[i] += r.torque_cmd_Nm[i] * r.torque_cmd_Nm[i];
      if (r.t_s >= kEsoSettleS - 0.5 * period_s_) {
        const double d = r.z2[i] - r.f_true[i];
        sum_eso2_[i] += d * d;
        if (i == 0) ++n_after_1_;
      }
    }
  }

  SimulationMetrics finish() const {
    SimulationMetrics m = metrics_;
    if (m.samples > 0) m.rotor_saturation_fraction = double(saturated_) / double(m.samples);
    m.max_tilt_deg = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0)) * kRadToDeg;
    m.max_target_tilt_deg = std::acos(std::clamp(min_cos_target_tilt_, -1.0, 1.0)) * kRadToDeg;
    if (n_after_10_ > 0)
      m.rms_position_error_after_10s_m = std::sqrt(sum_e2_after_10_ / double(n_after_10_));
    for (int i = 0; i < 3; ++i) {
      m.rms_angle_error_rad[i] =
          n_after_3_ > 0 ? std::sqrt(sum_angle2_[i] / double(n_after_3_)) : std::nan("");
      m.rms_eso_error_after_1s[i] =
          n_after_1_ > 0 ? std::sqrt(sum_eso2_[i] / double(n_after_1_)) : std::nan("");
      m.rms_torque_Nm[i] =
          m.samples > 0 ? std::sqrt(sum_torque2_[i] / double(m.samples)) : std::nan("");
    }
    if (n_accel_ > 0) m.rms_accel_error_m_s2 = std::sqrt(sum_accel2_ / double(n_accel_));
    return m;
  }

 private:
  static double nan_to(double v) {
    return std::isnan(v) ? -std::numeric_limits<double>::infinity() : v;
  }
  double period_s_;
  double gravity_m_s2_;
  SimulationMetrics metrics_{};
  bool have_3s_ = false;
  long n_after_3_ = 0, n_after_10_ = 0, n_after_1_ = 0, n_accel_ = 0, saturated_ = 0;
  double sum_e2_after_10_ = 0.0, sum_accel2_ = 0.0;
  double min_cos_tilt_ = 1.0, min_cos_target_tilt_ = 1.0;
  std::array<double, 3> sum_angle2_{}, sum_eso2_{}, sum_torque2_{};
};

}  // namespace

namespace {

/// cos φ cos θ of the state of sample `r` (the tilt's cosine), with the plant's sin_cos.
double sample_cos_tilt(const SampleRecord& r) {
  return sin_cos(r.state[kPhi]).cos * sin_cos(r.state[kTheta]).cos;
}

/// True (and `d` filled) when sample `r` leaves the bounds; nothing is built on the fast path.
/// `cos_tilt` is sample_cos_tilt(r).
bool diverges(const DivergenceBounds& b, double cos_max_tilt, const SampleRecord& r, bool observer,
              double cos_tilt, Divergence& d) {
  const auto exceeds = [&d](const char* cause, int axis, double value, double bound,
                            const std::string& what, const char* unit, const char* key) {
    d.cause = cause;
    d.axis = axis;
    d.value = value;
    d.bound = bound;
    d.reason = what + " " + format_number(value) + " " + unit + " exceeds bounds." + key + " = " +
               format_number(bound);
  };
  const auto not_finite = [&d](const char* cause, int axis, double value, const std::string& what) {
    d.cause = cause;
    d.axis = axis;
    d.value = value;
    d.reason = what + " is not finite (" + format_number(value, "nan") + ")";
  };
  const auto& x = r.state;
  for (int i = 0; i < kStateSize; ++i) {
    if (!std::isfinite(x[i])) {
      not_finite("plant-not-finite", -1, x[i], "state component " + std::to_string(i));
      return true;
    }
  }
  double e2 = 0.0;
  for (int i = 0; i < 3; ++i) e2 += square(x[kX + i] - r.ref_position_m[i]);
  if (const double e = std::sqrt(e2); e > b.max_position_error_m) {
    exceeds("position-error", -1, e, b.max_position_error_m, "position error", "m",
            "max_position_error_m");
    return true;
  }
  for (int i = 0; i < 3; ++i) {
    if (std::abs(x[kPhiDot + i]) > b.max_rate_rad_s) {
      exceeds("rate", i, x[kPhiDot + i], b.max_rate_rad_s, std::string(axis_name(i)) + " rate",
              "rad/s", "max_rate_rad_s");
      return true;
    }
  }
  // tilt > bound  <=>  cosφ cosθ < cos(bound), for bounds in (0, 180] deg.
  if (cos_tilt < cos_max_tilt) {
    exceeds("tilt", -1, tilt_rad(x[kPhi], x[kTheta]) * kRadToDeg, b.max_tilt_deg, "tilt", "deg",
            "max_tilt_deg");
    return true;
  }
  // Fast path (this runs every sample): |v| <= bound is false for NaN too, so one branch-free
  // pass decides whether any observer or torque value needs the detailed checks below.
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    inside &= std::abs(r.torque_cmd_Nm[i]) <= b.max_torque_command_Nm;
    if (observer) {
      inside &= std::abs(r.z1[i]) <= b.max_observer_rate_rad_s;
      inside &= std::abs(r.z2[i]) <= b.max_observer_disturbance_rad_s2;
    }
  }
  if (inside) return false;
  // The strings of a message are built only when a bound is exceeded.
  if (observer) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(r.z1[i]) || !std::isfinite(r.z2[i])) {
        const bool z1_bad = !std::isfinite(r.z1[i]);
        not_finite("observer-not-finite", i, z1_bad ? r.z1[i] : r.z2[i],
                   std::string(axis_name(i)) + " ESO " + (z1_bad ? "z1" : "z2"));
        return true;
      }
      if (std::abs(r.z1[i]) > b.max_observer_rate_rad_s) {
        exceeds("observer-rate", i, r.z1[i], b.max_observer_rate_rad_s,
                std::string(axis_name(i)) + " ESO z1", "rad/s", "max_observer_rate_rad_s");
        return true;
      }
      if (std::abs(r.z2[i]) > b.max_observer_disturbance_rad_s2) {
        exceeds("observer-disturbance", i, r.z2[i], b.max_observer_disturbance_rad_s2,
                std::string(axis_name(i)) + " ESO z2", "rad/s^2",
                "max_observer_disturbance_rad_s2");
        return true;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(r.torque_cmd_Nm[i])) {
      not_finite("torque-not-finite", i, r.torque_cmd_Nm[i],
                 std::string(axis_name(i)) + " commanded torque");
      return true;
    }
    if (std::abs(r.torque_cmd_Nm[i]) > b.max_torque_command_Nm) {
      exceeds("torque-command", i, r.torque_cmd_Nm[i], b.max_torque_command_Nm,
              std::string(axis_name(i)) + " commanded torque", "N m", "max_torque_command_Nm");
      return true;
    }
  }
  return false;
}

}  // namespace

void InitialState::validate(const std::string& prefix) const {
  for (int i = 0; i < 3; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    require_finite(prefix + ".position_m" + idx, position_m[i]);
    require_finite(prefix + ".velocity_m_s" + idx, velocity_m_s[i]);
    require_finite(prefix + ".angle_rad" + idx, angle_rad[i]);
    require_finite(prefix + ".rate_rad_s" + idx, rate_rad_s[i]);
  }
}

void DivergenceBounds::validate(const std::string& prefix) const {
  require_positive(prefix + ".max_position_error_m", max_position_error_m);
  require_positive(prefix + ".max_rate_rad_s", max_rate_rad_s);
  require_in_range(prefix + ".max_tilt_deg", max_tilt_deg, 1e-3, 180.0);
  require_positive(prefix + ".max_observer_rate_rad_s", max_observer_rate_rad_s);
  require_positive(prefix + ".max_observer_disturbance_rad_s2", max_observer_disturbance_rad_s2);
  require_positive(prefix + ".max_torque_command_Nm", max_torque_command_Nm);
}

void OutputOptions::validate(const std::string& prefix) const {
  require(decimation >= 1, prefix + ".decimation", decimation, ">= 1");
}

void ClosedLoopSetup::validate() const {
  require_positive("scenario.duration_s", duration_s);
  require(std::isfinite(sample_period_s) && sample_period_s > 0.0 && sample_period_s <= 0.1,
          "scenario.sample_period_s", sample_period_s, "in (0, 0.1]");
  require(duration_s >= sample_period_s, "scenario.duration_s", duration_s,
          ">= scenario.sample_period_s = " + format_number(sample_period_s) +
              " (a run of at least one sample)");
  require(duration_s / sample_period_s <= kMaxSetupSamples, "scenario.duration_s", duration_s,
          "at most " + format_number(kMaxSetupSamples) + " sample periods (" +
              format_number(kMaxSetupSamples * sample_period_s) +
              " s at this T): about a minute of computation at 2000x real time");
  const double logged_rows = duration_s / (sample_period_s * std::max(1, output.decimation));
  require(
      logged_rows <= kMaxSetupLoggedRows, "scenario.duration_s", duration_s,
      "at most " + format_number(kMaxSetupLoggedRows) +
          " logged rows of trajectory.csv (duration_s / (sample_period_s * "
          "output.decimation); that is " +
          format_number(kMaxSetupLoggedRows * sample_period_s * std::max(1, output.decimation)) +
          " s here): each row takes about 0.5 kB of memory and 0.8 kB of CSV; raise "
          "output.decimation for a longer run");
  vehicle.validate("vehicle");
  position.validate("position");
  for (int i = 0; i < 3; ++i) {
    adrc[i].validate(std::string("attitude.") + axis_name(i));
    pid[i].validate(std::string("pid.") + axis_name(i));
  }
  reference.validate("reference");
  initial.validate("initial");
  integrator.validate("integrator");
  disturbance.validate("disturbance");
  bounds.validate("bounds");
  output.validate("output");
  if (controller == AttitudeControllerKind::kUser && !user_controller) {
    throw InvalidInput(
        "attitude.controller = \"user\": no user controller factory (ClosedLoopSetup::"
        "user_controller, qc::set_user_controller; a scenario file cannot give one)");
  }
  if (controller != AttitudeControllerKind::kUser && user_controller) {
    throw InvalidInput("attitude.controller = \"" + to_string(controller) +
                       "\": a user controller (\"" + user_controller.name() +
                       "\") is set but not selected (qc::set_user_controller selects it)");
  }
}

void set_user_controller(ClosedLoopSetup& setup, UserControllerFactory factory) {
  if (!factory) throw InvalidInput("set_user_controller: the factory is empty");
  setup.controller = AttitudeControllerKind::kUser;
  setup.user_controller = std::move(factory);
}

double tilt_rad(double roll, double pitch) {
  return std::acos(std::clamp(sin_cos(roll).cos * sin_cos(pitch).cos, -1.0, 1.0));
}

Divergence check_divergence(const DivergenceBounds& b, const SampleRecord& r, bool observer) {
  Divergence d;
  diverges(b, std::cos(b.max_tilt_deg / kRadToDeg), r, observer, sample_cos_tilt(r), d);
  return d;
}

ClosedLoopSetup paper_sim_setup() { return ClosedLoopSetup{}; }

ClosedLoopSetup paper_experiment_setup() {
  ClosedLoopSetup s;
  s.duration_s = 70.0;
  s.sample_period_s = 0.002;
  s.reference.x_center_m = 5.0;
  s.reference.x_amplitude_m = 3.0;
  s.reference.y_center_m = 5.0;
  s.reference.y_amplitude_m = 3.0;
  s.reference.z_m = 2.0;
  s.reference.angular_rate_rad_s = 0.1;
  s.reference.yaw_mode = YawMode::kConstant;
  s.reference.yaw_rad = 0.0;
  s.initial.position_m = {5.0, 8.0, 2.0};
  return s;
}

VehicleParams true_vehicle(const ClosedLoopSetup& scenario) {
  VehicleParams v = scenario.vehicle;
  v.mass_kg *= scenario.disturbance.mismatch.mass_scale;
  for (int i = 0; i < 3; ++i) v.inertia_kg_m2[i] *= scenario.disturbance.mismatch.inertia_scale[i];
  return v;
}

long sample_count(const ClosedLoopSetup& setup) {
  return std::max(1L, std::lround(setup.duration_s / setup.sample_period_s));
}

namespace {

/// The record of a sample of the stepper (sim/closed_loop_stepper.h), for the log, the
/// metrics, the divergence check and the observer.
SampleRecord to_record(const ClosedLoopSample& s) {
  const FlightCommand& cmd = s.command;
  SampleRecord r;
  r.t_s = s.t_s;
  r.state = s.state;
  r.ref_position_m = s.reference.position_m;
  r.ref_velocity_m_s = s.reference.velocity_m_s;
  r.ref_accel_m_s2 = s.reference.accel_m_s2;
  r.virtual_accel = cmd.virtual_accel;
  r.thrust_cmd_N = cmd.wrench.thrust_N;
  r.target_angle_rad = cmd.target_angle_rad;
  r.ext_force_N = s.load.force_N;
  r.ext_torque_Nm = s.load.torque_Nm;
  r.measured_angle_rad = s.measurement.angle_rad;
  r.measured_rate_rad_s = s.measurement.rate_rad_s;
  for (int i = 0; i < 3; ++i) {
    r.rate_ref_rad_s[i] = cmd.axis[i].rate_ref_rad_s;
    r.z1[i] = cmd.axis[i].z1;
    r.z2[i] = cmd.axis[i].z2;
    r.torque_cmd_Nm[i] = cmd.axis[i].torque_Nm;
    r.torque_applied_Nm[i] = s.allocation.applied.torque_Nm[i];
    r.f_true[i] = s.f_true[i];
  }
  r.thrust_applied_N = s.allocation.applied.thrust_N;
  r.rotor_speed_rad_s = s.allocation.speed_rad_s;
  r.saturated = s.allocation.saturated;
  return r;
}

}  // namespace

SimulationResult simulate(const ClosedLoopSetup& scenario, const SimulationOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Validates the set-up, then makes the controller, reference and disturbance model.
  ClosedLoopStepper loop(scenario, options.added_disturbance);
  const double T = scenario.sample_period_s;
  const long n_samples = sample_count(scenario);

  SimulationResult result;
  result.planned_samples = n_samples;
  result.planned_duration_s = double(n_samples) * T;
  if (options.keep_log) {
    result.log.reserve(static_cast<std::size_t>(n_samples / scenario.output.decimation + 2));
  }
  MetricsAccumulator metrics(T, scenario.vehicle.gravity_m_s2);
  // A user controller's z1, z2 are checked when it says they are an observer's.
  const bool has_observer = scenario.controller == AttitudeControllerKind::kAdrc ||
                            (loop.controller().attitude().user() != nullptr &&
                             loop.controller().attitude().user()->has_observer());
  const double cos_max_tilt = std::cos(scenario.bounds.max_tilt_deg / kRadToDeg);
  const long progress_every = std::max(1L, n_samples / 100);
  const auto stop = [&result](const SampleRecord& r, long k, Divergence d, bool keep) {
    result.diverged = true;
    result.diverged_at_s = r.t_s;
    result.diverged_reason = d.reason;
    result.divergence = std::move(d);
    result.stopped_at_sample = k;
    if (keep) result.log.push_back(r);  // the sample at which the run stopped, always logged
  };

  for (long k = 0; k < n_samples; ++k) {
    if (k % kSimulateInterruptPollSamples == 0) throw_if_interrupted();
    // Measure, control, allocate at t_k (the stepper), then record.
    const ClosedLoopSample& sample = loop.begin_sample();
    const SampleRecord r = to_record(sample);

    // Divergence: the plant state at the sample, then the observer state z[k] and command
    // u[k] the controller used (the first cause stops the run; the sample is logged).
    const double cos_tilt = sample_cos_tilt(r);
    if (Divergence d; diverges(scenario.bounds, cos_max_tilt, r, has_observer, cos_tilt, d)) {
      stop(r, k, std::move(d), options.keep_log);
      break;
    }
    const PlantState<double>& dx = sample.state_rate;
    metrics.add(r, {dx[kVx], dx[kVy], dx[kVz]}, cos_tilt);
    if (options.observer) options.observer(r);
    if (options.keep_log && k % scenario.output.decimation == 0) result.log.push_back(r);
    if (options.progress && k % progress_every == 0)
      options.progress(double(k) / double(n_samples));

    try {
      loop.finish_sample();  // integrate over [t_k, t_k + T] with the input held
    } catch (const NumericalFailure& e) {
      Divergence d;
      d.cause = "integration";
      d.reason = e.what();
      // The sample itself was recorded above; log it as the last one if decimation skipped it.
      stop(r, k, std::move(d), options.keep_log && k % scenario.output.decimation != 0);
      break;
    }
    result.simulated_s = double(k + 1) * T;
  }
  result.metrics = metrics.finish();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace qc
