// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The extension point for a user's own attitude controller: derive from
/// qc::UserAttitudeController, give a ClosedLoopSetup a factory of it (qc::set_user_controller,
/// sim/closed_loop.h), and `qc::simulate`, the closed-loop `falsify` (falsify/closed_loop.h)
/// and the gain-region `performance` condition (qc::user_controller_performance,
/// certify/performance.h) run the closed loop of Figure 1 with it in place of the paper's
/// attitude controller (24) + (16)-(17) + (20). The position laws (9)-(10), the target angles
/// (11)-(12), the plant, the rotors and the disturbances stay the scenario's.
///
/// A user controller runs on `double` only: the templated loop (qc::ClosedLoopStepperOf<S> on
/// qc::AutoDiff, qc::Interval, interval jets) refuses a set-up with one (qc::InvalidInput at
/// construction), since a virtual call cannot be written once for every scalar. The program
/// (`quadcert`) loads no C++ code: the route for a C++ controller is the library; for a Python
/// one, `quadcert.simulate(controller=...)`.
///
/// Example (examples/consumer/linear_adrc.h is a complete one, a linear ADRC):
/// @code
///   class Damper final : public qc::UserAttitudeController {
///    public:
///     void reset() override {}
///     std::array<qc::AxisCommand, 3> step(const std::array<qc::AxisMeasurement, 3>& m) override {
///       std::array<qc::AxisCommand, 3> c{};
///       for (int i = 0; i < 3; ++i) c[i].torque_Nm = -0.01 * m[i].rate_rad_s;
///       return c;
///     }
///     std::string name() const override { return "damper"; }
///     std::unique_ptr<qc::UserAttitudeController> clone() const override {
///       return std::make_unique<Damper>(*this);
///     }
///   };
///   qc::ClosedLoopSetup setup = qc::paper_sim_setup();
///   qc::set_user_controller(setup, {"damper", [](double) { return std::make_unique<Damper>(); }});
///   const qc::SimulationResult r = qc::simulate(setup);
/// @endcode

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "quadcert/control/axis_io.h"

namespace qc {

/// A user's attitude controller of the three axes (roll, pitch, yaw), on `double`.
///
/// The loop calls step() once per sample k, at t_k = k·T, with per axis the target angle ρ
/// (φ^d, θ^d of (11)-(12), ψ^d of the reference), the measured angle and the measured rate
/// (with the scenario's noise), and applies the returned torques (AxisCommand::torque_Nm,
/// [N·m]) through the rotor allocation and clamping, held over [t_k, t_k+1). The other fields
/// of AxisCommand are telemetry for trajectory.csv (rate_ref_rad_s: the rate reference v if the
/// controller has one; z1, z2: an observer's estimates of the rate and of the total
/// disturbance, NaN when it has none). When has_observer() is true, z1 and z2 are checked
/// against the scenario's bounds.max_observer_rate_rad_s and
/// bounds.max_observer_disturbance_rad_s2 as the built-in ADRC's are.
///
/// The torque is also checked against bounds.max_torque_command_Nm. The "true total
/// disturbance" f of trajectory.csv stays defined with the scenario's ADRC b0 (sim/closed_loop.h).
class UserAttitudeController {
 public:
  virtual ~UserAttitudeController() = default;
  /// Back to the state before the first sample. The simulator does not need it (every run
  /// gets a fresh controller from the factory); AttitudeControllerOf<double>::reset() calls it.
  virtual void reset() = 0;
  /// One sample of the three axes (index 0 roll, 1 pitch, 2 yaw); may throw qc::InvalidInput,
  /// which stops the run and reaches the caller.
  virtual std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>& m) = 0;
  /// A short name for reports (summary.json's `user_controller`), e.g. "linear-adrc".
  virtual std::string name() const = 0;
  /// A copy with the same state (a stepper is a value: copying it copies its controller).
  virtual std::unique_ptr<UserAttitudeController> clone() const = 0;
  /// Whether AxisCommand::z1, z2 are an observer's estimates to check against the bounds.
  virtual bool has_observer() const { return false; }

 protected:
  UserAttitudeController() = default;
  UserAttitudeController(const UserAttitudeController&) = default;
  UserAttitudeController& operator=(const UserAttitudeController&) = default;
};

/// A user controller held by value: copying it clones the controller (so that
/// qc::AttitudeControllerOf<double> and the loop around it stay value types).
class UserAttitude {
 public:
  /// Takes `controller`; throws InvalidInput when it is null.
  explicit UserAttitude(std::unique_ptr<UserAttitudeController> controller);
  UserAttitude(const UserAttitude& other);
  UserAttitude& operator=(const UserAttitude& other);
  UserAttitude(UserAttitude&&) noexcept = default;
  UserAttitude& operator=(UserAttitude&&) noexcept = default;
  ~UserAttitude() = default;

  void reset() { c_->reset(); }
  std::array<AxisCommand, 3> step(const std::array<AxisMeasurement, 3>& m) { return c_->step(m); }
  std::string name() const { return c_->name(); }
  bool has_observer() const { return c_->has_observer(); }
  /// The controller itself (never null).
  const UserAttitudeController& controller() const { return *c_; }
  UserAttitudeController& controller() { return *c_; }

 private:
  std::unique_ptr<UserAttitudeController> c_;
};

/// How a ClosedLoopSetup makes a user controller: `make(T)` returns a fresh controller for
/// sample period T [s] (called once per run, so that every run starts from the controller's
/// initial state; it must be safe to call from several threads when the set-up is run by
/// several, as falsify's and gain-region's searches do).
///
/// Two factories are equal when they are copies of the same one (they share `make`), or both
/// empty: a std::function cannot be compared, and equality of set-ups (ClosedLoopSetup::
/// operator==) must not call it.
class UserControllerFactory {
 public:
  using Make = std::function<std::unique_ptr<UserAttitudeController>(double sample_period_s)>;
  UserControllerFactory() = default;
  /// `name` labels the reports; throws InvalidInput when `make` is empty.
  UserControllerFactory(std::string name, Make make);
  /// Whether a factory is set.
  explicit operator bool() const { return make_ != nullptr; }
  /// A fresh controller for sample period T [s]. Throws InvalidInput when no factory is set,
  /// when T is not finite and > 0, or when the factory returns null.
  UserAttitude make(double sample_period_s) const;
  const std::string& name() const { return name_; }
  bool operator==(const UserControllerFactory& other) const {
    return make_ == other.make_ && name_ == other.name_;
  }

 private:
  std::string name_;
  /// Shared, never changed: copies of a set-up share the factory (and compare equal).
  std::shared_ptr<const Make> make_;
};

}  // namespace qc
