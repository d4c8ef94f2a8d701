// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Attitude controllers: per axis a PD outer loop (24) producing a rate reference, and an inner
/// rate loop producing a torque. Two inner loops: the paper's ADRC (ESO (16)-(17) + NLSEF (20))
/// and the dual closed-loop PID baseline of §5.2 (angle loop + rate PID).
///
/// Controllers are I/O-free: parameters in, `step(measurement) -> command`, their own state,
/// `reset()`.

#include <array>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "quadcert/control/axis_io.h"
#include "quadcert/control/eso.h"
#include "quadcert/control/nlsef.h"
#include "quadcert/control/outer_loop.h"
#include "quadcert/control/user_attitude.h"
#include "quadcert/model/vehicle.h"

namespace qc {

enum AttitudeAxis : int { kRoll = 0, kPitch = 1, kYaw = 2 };
const char* axis_name(int axis);  ///< "roll", "pitch", "yaw"

/// All gains of one ADRC axis on scalar `S`. Defaults: the roll column of Table 2 plus the
/// notes' δ, σ.
template <class S>
struct AdrcAxisParamsOf {
  EsoGainsOf<S> eso{};
  NlsefGainsOf<S> nlsef{};
  OuterLoopGainsOf<S> outer{};
  /// Throws InvalidInput naming the key (`double` instantiation).
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const AdrcAxisParamsOf&) const = default;
  /// The same gains on scalar `T`.
  template <class T>
  AdrcAxisParamsOf<T> cast() const {
    return {eso.template cast<T>(), nlsef.template cast<T>(), outer.template cast<T>()};
  }
};
using AdrcAxisParams = AdrcAxisParamsOf<double>;
template <>
void AdrcAxisParamsOf<double>::validate(const std::string& prefix) const;

/// Table 2 for roll, pitch, yaw.
std::array<AdrcAxisParams, 3> table2_adrc_params();

/// All gains of one PID axis on scalar `S`: angle loop of the form (24) and a rate PID giving
/// torque.
template <class S>
struct PidAxisParamsOf {
  OuterLoopGainsOf<S> angle{};  ///< angle loop (same form as (24))
  S rate_kp = S(0.0);           ///< [N·m/(rad/s)]
  S rate_ki = S(0.0);           ///< [N·m/rad]
  S rate_kd = S(0.0);           ///< [N·m·s/rad]
  /// Throws InvalidInput naming the key (`double` instantiation).
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const PidAxisParamsOf&) const = default;
  /// The same gains on scalar `T`.
  template <class T>
  PidAxisParamsOf<T> cast() const {
    return {angle.template cast<T>(), T(rate_kp), T(rate_ki), T(rate_kd)};
  }
};
using PidAxisParams = PidAxisParamsOf<double>;
template <>
void PidAxisParamsOf<double>::validate(const std::string& prefix) const;

/// Sample period at which the PID baseline is matched to the ADRC inner loop: T = 1 ms of the
/// paper's §5.1 simulation, the period Table 2's gains were published for. [s]
inline constexpr double kPidTuningSamplePeriodS = 1e-3;
/// Ratio of the rate loop's bandwidth K/I to the integral corner Ki/K. With one decade the PI
/// zero shortens the rise time by 20 % (measured by AttitudeTest); at 30 the integral still
/// removes steady error but changes the rise time by only a few per cent.
inline constexpr double kPidIntegralCornerRatio = 30.0;

/// 10-90 % rise times [s] of the ADRC inner loop (Table 2 gains) on a 1 rad/s rate step from
/// rest, on the single-axis rate plant of `vehicle`'s inertia, sampled at
/// kPidTuningSamplePeriodS: measured with qc::rate_step_response (the PID baseline's target).
std::array<double, 3> adrc_rate_rise_times_s(const VehicleParams& vehicle = {});

/// The project's PID baseline gains (README "PID baseline"): angle loop identical to the ADRC's
/// (24) with Table 2's p, d; rate gains tuned on `vehicle` so that the undisturbed rate-step
/// rise time matches the ADRC inner loop's (adrc_rate_rise_times_s, notes §3).
std::array<PidAxisParams, 3> default_pid_params(const VehicleParams& vehicle = {});

/// The value of a telemetry field that has no value (the PID baseline's ESO state z1, z2): NaN
/// on `double` and AD; on an interval scalar, which cannot hold NaN, the whole line [-∞, +∞]
/// (it says nothing).
template <class S>
S no_estimate() {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if constexpr (IntervalScalar<S>) {
    return S(-kInf, kInf);
  } else {
    return S(kNan);
  }
}

/// The ADRC controller of one axis on scalar `S`: (24) -> (20) with the ESO (16)-(17).
template <class S>
class AdrcAxisControllerOf {
 public:
  /// Throws InvalidInput for invalid gains or period (`double` instantiation).
  AdrcAxisControllerOf(const AdrcAxisParamsOf<S>& params, const S& sample_period_s, bool wrap_angle)
      : params_(params),
        outer_(params.outer, sample_period_s, wrap_angle),
        eso_(params.eso, sample_period_s) {
    if constexpr (std::is_same_v<S, double>) params_.validate("attitude");
  }
  /// Back to the initial state: ESO z = 0, no previous target.
  void reset() {
    outer_.reset();
    eso_.reset();
  }
  /// Back to the initial state with the ESO at (z1, z2) (a shooting node of the Ipopt
  /// transcription starts the observer there).
  void reset(const S& z1, const S& z2) {
    outer_.reset();
    eso_.reset(z1, z2);
  }
  /// Continues a run in the state (ESO z[k] = (z1, z2), previous target ρ[k-1]): a
  /// set-valued analysis restarts the controller from its own state variables this way
  /// (reach/sampled_loop.h).
  void restore(const S& z1, const S& z2, const S& previous_target_rad) {
    eso_.reset(z1, z2);
    outer_.restore(previous_target_rad);
  }
  /// One sample: (24) gives v, then the inner loop.
  AxisCommandOf<S> step(const AxisMeasurementOf<S>& m) {
    const S v = outer_.step(m.target_rad, m.angle_rad, m.rate_rad_s);  // (24)
    return step_rate(v, m.rate_rad_s);
  }
  /// Inner loop only: command for a given rate reference v (bypasses (24)).
  AxisCommandOf<S> step_rate(const S& rate_ref_rad_s, const S& measured_rate_rad_s) {
    const AxisCommandOf<S> c = rate_command(rate_ref_rad_s);
    observe(measured_rate_rad_s, c.torque_Nm);
    return c;
  }
  /// The first half of step_rate: the command (20) for rate reference v from the ESO state
  /// z[k], without advancing the observer.
  AxisCommandOf<S> rate_command(const S& rate_ref_rad_s) const {
    AxisCommandOf<S> c;
    c.rate_ref_rad_s = rate_ref_rad_s;
    c.z1 = eso_.z1();
    c.z2 = eso_.z2();
    c.torque_Nm = nlsef(params_.nlsef, params_.eso.b0, rate_ref_rad_s, c.z1, c.z2);  // (20)
    return c;
  }
  /// The second half of step_rate: the ESO update (16)-(17) to z[k+1] with the measured rate
  /// and the torque applied (the commanded one in the loop).
  void observe(const S& measured_rate_rad_s, const S& torque_Nm) {
    eso_.update(measured_rate_rad_s, torque_Nm);
  }
  const AdrcAxisParamsOf<S>& params() const { return params_; }
  const NonlinearEsoOf<S>& eso() const { return eso_; }
  const OuterLoopPdOf<S>& outer() const { return outer_; }

 private:
  AdrcAxisParamsOf<S> params_;
  OuterLoopPdOf<S> outer_;
  NonlinearEsoOf<S> eso_;
};
using AdrcAxisController = AdrcAxisControllerOf<double>;

/// The PID baseline of one axis on scalar `S`: (24)-form angle loop, then a rate PID.
template <class S>
class PidAxisControllerOf {
 public:
  /// Throws InvalidInput for invalid gains or period (`double` instantiation).
  PidAxisControllerOf(const PidAxisParamsOf<S>& params, const S& sample_period_s, bool wrap_angle)
      : params_(params),
        sample_period_s_(sample_period_s),
        outer_(params.angle, sample_period_s, wrap_angle) {
    if constexpr (std::is_same_v<S, double>) params_.validate("pid");
  }
  /// Back to the initial state: no integral, no previous error or target.
  void reset() {
    outer_.reset();
    integral_ = S(0.0);
    previous_error_ = S(0.0);
    has_previous_ = false;
  }
  /// One sample: the angle loop gives v, then the rate PID.
  AxisCommandOf<S> step(const AxisMeasurementOf<S>& m) {
    const S v = outer_.step(m.target_rad, m.angle_rad, m.rate_rad_s);
    return step_rate(v, m.rate_rad_s);
  }
  /// Rate PID only: torque for a given rate reference v.
  AxisCommandOf<S> step_rate(const S& rate_ref_rad_s, const S& measured_rate_rad_s) {
    const S error = rate_ref_rad_s - measured_rate_rad_s;
    const S derivative = has_previous_ ? S((error - previous_error_) / sample_period_s_) : S(0.0);
    integral_ += error * sample_period_s_;
    previous_error_ = error;
    has_previous_ = true;
    AxisCommandOf<S> c;
    c.rate_ref_rad_s = rate_ref_rad_s;
    c.z1 = no_estimate<S>();
    c.z2 = no_estimate<S>();
    c.torque_Nm =
        params_.rate_kp * error + params_.rate_ki * integral_ + params_.rate_kd * derivative;
    return c;
  }
  const PidAxisParamsOf<S>& params() const { return params_; }

 private:
  PidAxisParamsOf<S> params_;
  S sample_period_s_;
  OuterLoopPdOf<S> outer_;
  S integral_ = S(0.0);
  S previous_error_ = S(0.0);
  bool has_previous_ = false;
};
using PidAxisController = PidAxisControllerOf<double>;

/// The attitude controller of a set-up: the paper's ADRC, the PID baseline, or a user's own
/// (control/user_attitude.h: `double` only, never read from a scenario file).
enum class AttitudeControllerKind { kAdrc, kPid, kUser };
AttitudeControllerKind parse_attitude_controller_kind(const std::string& name);
std::string to_string(AttitudeControllerKind kind);

/// Three axes of one kind (roll, pitch unwrapped; yaw wrapped to (-π, π]).
template <class Axis, class Params>
class ThreeAxisOf {
 public:
  template <class S>
  ThreeAxisOf(const std::array<Params, 3>& p, const S& sample_period_s)
      : axes_{Axis(p[0], sample_period_s, false), Axis(p[1], sample_period_s, false),
              Axis(p[2], sample_period_s, true)} {}
  void reset() {
    for (auto& a : axes_) a.reset();
  }
  template <class M>
  auto step(const std::array<M, 3>& m) {
    return std::array{axes_[0].step(m[0]), axes_[1].step(m[1]), axes_[2].step(m[2])};
  }
  const Axis& axis(int i) const { return axes_[std::size_t(i)]; }
  Axis& axis(int i) { return axes_[std::size_t(i)]; }

 private:
  std::array<Axis, 3> axes_;
};

/// The attitude controller: three ADRC axes or three PID axes, a closed set (std::variant) on
/// scalar `S`, so that the loop around it can be generic and no virtual call is needed. On
/// `double` only, a third alternative holds a user's controller (control/user_attitude.h,
/// qc::UserAttitude): one virtual call per sample; the ADRC and PID alternatives run as on
/// every other scalar.
template <class S>
class AttitudeControllerOf {
 public:
  static constexpr bool kIsDouble = std::is_same_v<S, double>;
  using Adrc = ThreeAxisOf<AdrcAxisControllerOf<S>, AdrcAxisParamsOf<S>>;
  using Pid = ThreeAxisOf<PidAxisControllerOf<S>, PidAxisParamsOf<S>>;
  explicit AttitudeControllerOf(Adrc adrc) : axes_(std::move(adrc)) {}
  explicit AttitudeControllerOf(Pid pid) : axes_(std::move(pid)) {}
  /// A user's controller (`double` only).
  explicit AttitudeControllerOf(UserAttitude user) requires kIsDouble : axes_(std::move(user)) {}
  /// Every axis back to its initial state.
  void reset() {
    std::visit([](auto& a) { a.reset(); }, axes_);
  }
  /// One sample of the three axes (roll, pitch, yaw).
  std::array<AxisCommandOf<S>, 3> step(const std::array<AxisMeasurementOf<S>, 3>& m) {
    return std::visit([&m](auto& a) { return a.step(m); }, axes_);
  }
  AttitudeControllerKind kind() const {
    switch (axes_.index()) {
      case 0:
        return AttitudeControllerKind::kAdrc;
      case 1:
        return AttitudeControllerKind::kPid;
      default:
        return AttitudeControllerKind::kUser;
    }
  }
  /// "adrc", "pid", or the user controller's own name().
  std::string name() const {
    if constexpr (kIsDouble) {
      if (const UserAttitude* u = user()) return u->name();
    }
    return to_string(kind());
  }
  /// The ADRC axes, or null for a PID controller.
  const Adrc* adrc() const { return std::get_if<Adrc>(&axes_); }
  Adrc* adrc() { return std::get_if<Adrc>(&axes_); }
  /// The PID axes, or null for an ADRC controller.
  const Pid* pid() const { return std::get_if<Pid>(&axes_); }
  /// The user's controller, or null for a built-in one (`double` only).
  const UserAttitude* user() const requires kIsDouble { return std::get_if<UserAttitude>(&axes_); }

 private:
  std::conditional_t<kIsDouble, std::variant<Adrc, Pid, UserAttitude>, std::variant<Adrc, Pid>>
      axes_;
};
using AttitudeController = AttitudeControllerOf<double>;

/// Three ADRC axes with `p` at sample period T [s] (throws InvalidInput for invalid gains).
AttitudeController make_adrc_attitude(const std::array<AdrcAxisParams, 3>& p,
                                      double sample_period_s);
/// Three PID axes with `p` at sample period T [s] (throws InvalidInput for invalid gains).
AttitudeController make_pid_attitude(const std::array<PidAxisParams, 3>& p, double sample_period_s);

}  // namespace qc
