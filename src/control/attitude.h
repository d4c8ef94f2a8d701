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
#include <memory>
#include <string>

#include "control/eso.h"
#include "control/nlsef.h"
#include "control/outer_loop.h"
#include "model/vehicle.h"

namespace qc {

enum AttitudeAxis : int { kRoll = 0, kPitch = 1, kYaw = 2 };
const char* axis_name(int axis);  ///< "roll", "pitch", "yaw"

/// All gains of one ADRC axis. Defaults: the roll column of Table 2 plus the notes' δ, σ.
struct AdrcAxisParams {
  EsoGains eso{};
  NlsefGains nlsef{};
  OuterLoopGains outer{};
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const AdrcAxisParams&) const = default;
};

/// Table 2 for roll, pitch, yaw.
std::array<AdrcAxisParams, 3> table2_adrc_params();

/// All gains of one PID axis: angle loop of the form (24) and a rate PID giving torque.
struct PidAxisParams {
  OuterLoopGains angle{};  ///< angle loop (same form as (24))
  double rate_kp = 0.0;    ///< [N·m/(rad/s)]
  double rate_ki = 0.0;    ///< [N·m/rad]
  double rate_kd = 0.0;    ///< [N·m·s/rad]
  void validate(const std::string& prefix) const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const PidAxisParams&) const = default;
};

/// 10-90 % rise times of the ADRC inner loop (Table 2 gains, T = 1 ms, the notes' vehicle
/// inertia I_x = I_y = 2e-3, I_z = 3.5e-3 kg·m²) on a 1 rad/s rate step from rest, measured
/// with qc::rate_step_response; the PID rate gains are derived from them, and
/// AttitudeTest.PidRiseTimeWithin20PercentOfAdrc re-measures both. [s]
inline constexpr double kPidTargetRiseTimeRollS = 0.084;
inline constexpr double kPidTargetRiseTimePitchS = 0.084;
inline constexpr double kPidTargetRiseTimeYawS = 0.409;
/// Ratio of the rate loop's bandwidth K/I to the integral corner Ki/K. With one decade the PI
/// zero shortens the rise time by 20 % (measured by AttitudeTest); at 30 the integral still
/// removes steady error but changes the rise time by only a few per cent.
inline constexpr double kPidIntegralCornerRatio = 30.0;

/// The project's PID baseline gains (README "PID baseline"): angle loop identical to the ADRC's
/// (24) with Table 2's p, d; rate gains tuned on `vehicle` so that the undisturbed rate-step
/// rise time matches the ADRC inner loop's (notes §3).
std::array<PidAxisParams, 3> default_pid_params(const VehicleParams& vehicle = {});

/// One axis's measurement and target.
struct AxisMeasurement {
  double target_rad = 0.0;  ///< ρ: target angle [rad]
  double angle_rad = 0.0;   ///< measured angle [rad]
  double rate_rad_s = 0.0;  ///< measured angle rate (x1 of (13)) [rad/s]
};

/// One axis's command and telemetry.
struct AxisCommand {
  double torque_Nm = 0.0;       ///< u of (20), the commanded torque [N·m]
  double rate_ref_rad_s = 0.0;  ///< v of (24) [rad/s]
  double z1 = 0.0;              ///< ESO z1[k] used for this command (NaN for PID) [rad/s]
  double z2 = 0.0;              ///< ESO z2[k] used for this command (NaN for PID) [rad/s²]
};

/// The ADRC controller of one axis: (24) -> (20) with the ESO (16)-(17).
class AdrcAxisController {
 public:
  AdrcAxisController(const AdrcAxisParams& params, double sample_period_s, bool wrap_angle);
  void reset();
  AxisCommand step(const AxisMeasurement& m);
  /// Inner loop only: command for a given rate reference v (bypasses (24)).
  AxisCommand step_rate(double rate_ref_rad_s, double measured_rate_rad_s);
  const AdrcAxisParams& params() const { return params_; }
  const NonlinearEso& eso() const { return eso_; }

 private:
  AdrcAxisParams params_;
  OuterLoopPd outer_;
  NonlinearEso eso_;
};

/// The PID baseline of one axis.
class PidAxisController {
 public:
  PidAxisController(const PidAxisParams& params, double sample_period_s, bool wrap_angle);
  void reset();
  AxisCommand step(const AxisMeasurement& m);
  AxisCommand step_rate(double rate_ref_rad_s, double measured_rate_rad_s);

 private:
  PidAxisParams params_;
  double sample_period_s_;
  OuterLoopPd outer_;
  double integral_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_ = false;
};

/// Three axes of either kind behind one interface (one virtual call per sample).
class AttitudeController {
 public:
  virtual ~AttitudeController() = default;
  virtual void reset() = 0;
  virtual std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>& m) = 0;
  virtual std::string name() const = 0;
};

enum class AttitudeControllerKind { kAdrc, kPid };
AttitudeControllerKind parse_attitude_controller_kind(const std::string& name);
std::string to_string(AttitudeControllerKind kind);

std::unique_ptr<AttitudeController> make_adrc_attitude(const std::array<AdrcAxisParams, 3>& p,
                                                       double sample_period_s);
std::unique_ptr<AttitudeController> make_pid_attitude(const std::array<PidAxisParams, 3>& p,
                                                      double sample_period_s);

}  // namespace qc
