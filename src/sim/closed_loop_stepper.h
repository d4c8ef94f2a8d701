// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The sampled-data closed loop of Figure 1, written once and templated on the scalar: one
/// sample of qc::ClosedLoopStepperOf<S> is
///
///   measure x(t_k) -> controller step (FlightControllerOf<S>: (9)-(12), (24), (16)-(17), (20)
///   or PID) -> allocate and clamp (model/rotors.h) -> hold the applied wrench and Ω_r and
///   integrate (1)-(6) over [t_k, t_k + T] (RK4 with integrator.substeps steps)
///
/// (shared/paper-notes.md §3, "sampled-data timing"). qc::simulate (sim/closed_loop.h) drives
/// it on `double`; an analysis runs it on qc::AutoDiff (derivatives of the loop with respect to
/// an initial state or a parameter carried by the scalar) or qc::Interval (an enclosure of the
/// loop over a box of initial states and of external loads).
///
/// What differs between the scalars, and why:
///  - `double`: the scenario's DisturbanceModel acts exactly as in the simulator (force and
///    torque varying with t inside the interval, turbulence and the added series held from the
///    sample, measurement noise added to the measured angles and rates), and the integrator is
///    integrator.method (rk4 or dopri5).
///  - other scalars: the external force and torque are an ExternalLoadFunction<S> t -> load (an
///    interval analysis passes bounds); measurement noise is not modelled (a noise set would be
///    a load on the measurement, which the functor does not carry); the integrator must be rk4
///    (dopri5's step-size control compares error norms and stays on `double`: InvalidInput).
///  - On qc::Interval the enclosure is that of the RK4-discretised loop from every point of the
///    initial box, not of the exact flow of (1)-(6) between samples (RK4's truncation error is
///    not bounded here; a validated integrator is the reachability analysis' part). Interval
///    arithmetic evaluates each equation as written, so a quantity that appears twice (the ESO
///    update z1 + T·(... - β1·z1 ...)) widens the box more than the map contracts it: the
///    widths grow geometrically with the samples even where the loop is contracting.

#include <array>
#include <type_traits>
#include <utility>

#include "quadcert/control/attitude.h"
#include "quadcert/control/flight_controller.h"
#include "quadcert/core/error.h"
#include "quadcert/model/plant.h"
#include "quadcert/model/rotors.h"
#include "quadcert/sim/closed_loop.h"
#include "quadcert/sim/disturbance.h"
#include "quadcert/sim/integrator.h"
#include "quadcert/sim/reference.h"

namespace qc {

/// Everything known at sample k of the loop, on scalar `S` (the per-sample observables).
template <class S>
struct ClosedLoopSampleOf {
  long index = 0;                        ///< k
  double t_s = 0.0;                      ///< t_k = k·T [s]
  PlantState<S> state{};                 ///< x(t_k) (model/plant.h StateIndex)
  PlantState<S> state_rate{};            ///< dx/dt at t_k under the input held over the interval
  FlightReference reference{};           ///< the reference at t_k (exact: `double`)
  FlightMeasurementOf<S> measurement{};  ///< what the controller saw (noise on `double` only)
  FlightCommandOf<S> command{};          ///< the controller's command and telemetry
  AllocationOf<S> allocation{};          ///< clamped rotor speeds, applied wrench, Ω_r
  ExternalLoadOf<S> load{};              ///< external force and torque at t_k
  /// True total disturbance per axis (notes §3): the plant's angular acceleration at t_k under
  /// the inputs held over [t_k, t_k+1), minus b0·u[k] with u[k] the commanded torque and b0 the
  /// scenario's ADRC b0 of that axis. [rad/s²]
  std::array<S, 3> f_true{};
};
using ClosedLoopSample = ClosedLoopSampleOf<double>;

/// The plant state of an InitialState (position, velocity, angles, rates).
inline PlantState<double> initial_plant_state(const InitialState& initial) {
  PlantState<double> x{};
  for (int i = 0; i < 3; ++i) {
    x[kX + i] = initial.position_m[i];
    x[kVx + i] = initial.velocity_m_s[i];
    x[kPhi + i] = initial.angle_rad[i];
    x[kPhiDot + i] = initial.rate_rad_s[i];
  }
  return x;
}

/// The attitude controller of `setup` on scalar `S` (the scenario's gains as constants of `S`,
/// the sample period as S(T)). A user controller (`setup.controller` kUser) is made by its
/// factory on `double`; on any other scalar it throws InvalidInput.
template <class S>
AttitudeControllerOf<S> make_attitude_of(const ClosedLoopSetup& setup) {
  using Controller = AttitudeControllerOf<S>;
  if (setup.controller == AttitudeControllerKind::kUser) {
    if constexpr (std::is_same_v<S, double>) {
      return Controller(setup.user_controller.make(setup.sample_period_s));
    } else {
      throw InvalidInput("attitude.controller = \"user\": a user controller (\"" +
                         setup.user_controller.name() +
                         "\") runs on double only, not on the scalar of this analysis");
    }
  }
  const S period(setup.sample_period_s);
  if (setup.controller == AttitudeControllerKind::kAdrc) {
    std::array<AdrcAxisParamsOf<S>, 3> p{};
    for (int i = 0; i < 3; ++i) p[i] = setup.adrc[i].template cast<S>();
    return Controller(typename Controller::Adrc(p, period));
  }
  std::array<PidAxisParamsOf<S>, 3> p{};
  for (int i = 0; i < 3; ++i) p[i] = setup.pid[i].template cast<S>();
  return Controller(typename Controller::Pid(p, period));
}

/// The controller parameters of `setup`: its position gains and target-angle form, with the
/// nominal (not mismatched) mass and gravity.
inline FlightControllerParams flight_controller_params(const ClosedLoopSetup& setup) {
  FlightControllerParams p;
  p.position = setup.position;
  p.nominal_mass_kg = setup.vehicle.mass_kg;
  p.gravity_m_s2 = setup.vehicle.gravity_m_s2;
  p.target_angle_form = setup.target_angle_form;
  return p;
}

/// A non-owning reference to an ExternalLoadFunction as the load of HeldInputPlantOf (so that a
/// stepper stays cheap to copy: a set-valued analysis copies it to split a set).
template <class S>
struct ExternalLoadFunctionRef {
  const ExternalLoadFunction<S>* function;
  explicit operator bool() const { return function != nullptr && bool(*function); }
  ExternalLoadOf<S> operator()(double t_s) const { return (*function)(t_s); }
};

/// The closed loop of a ClosedLoopSetup on scalar `S`, sample by sample (see the file comment).
/// A value type: copying it copies the plant, controller, reference and disturbance states.
///
/// Use: `begin_sample()` (measure, control, allocate at t_k; returns the sample's observables),
/// then `finish_sample()` (integrate to t_k + T); or `step()` for both. Calling them out of
/// order throws InvalidInput.
template <class S>
class ClosedLoopStepperOf {
 public:
  static constexpr bool kIsDouble = std::is_same_v<S, double>;

  /// The simulator's loop on `double`: the initial state of `setup`, its DisturbanceModel with
  /// `added` (optional, not owned, must outlive the stepper) on top. Throws InvalidInput for an
  /// invalid set-up or an added series on another sample period.
  explicit ClosedLoopStepperOf(const ClosedLoopSetup& setup,
                               const DisturbanceSeries* added = nullptr) requires kIsDouble
      : ClosedLoopStepperOf(setup, initial_plant_state(setup.initial), added, Private{}) {}

  /// The loop on scalar `S` from plant state `initial` (the ESO starts at zero), with the
  /// external force and torque `load` (empty: none; setup.disturbance's forces, torques and
  /// noise are not used: pass them as `load`). The vehicle mismatch of setup.disturbance applies
  /// as on `double` (true_vehicle). Throws InvalidInput for an invalid set-up or
  /// integrator.method other than rk4.
  ClosedLoopStepperOf(const ClosedLoopSetup& setup, const PlantState<S>& initial,
                      ExternalLoadFunction<S> load = {}) requires(!kIsDouble)
      : ClosedLoopStepperOf(setup, initial, std::move(load), Private{}) {
    if (setup_.integrator.method != IntegratorMethod::kRk4) {
      throw InvalidInput("integrator.method = \"" + to_string(setup_.integrator.method) +
                         "\": the closed loop on a non-double scalar integrates with rk4 only");
    }
  }

  /// Sample k at t_k = k·T: the reference, the measurement (plant state, plus noise on
  /// `double`), the controller step (which also advances its ESO to z[k+1]), the allocation of
  /// the command, dx/dt at t_k under the held input, the load and the true total disturbance.
  const ClosedLoopSampleOf<S>& begin_sample() {
    if (in_sample_) throw InvalidInput("ClosedLoopStepper: begin_sample() twice");
    in_sample_ = true;
    ClosedLoopSampleOf<S>& s = sample_;
    s.index = k_;
    s.t_s = double(k_) * setup_.sample_period_s;
    const double t = s.t_s;
    s.reference = reference_.at(t);
    if constexpr (kIsDouble) load_.advance_to_sample();
    for (int i = 0; i < 3; ++i) {
      s.measurement.position_m[i] = x_[kX + i];
      s.measurement.velocity_m_s[i] = x_[kVx + i];
      if constexpr (kIsDouble) {
        s.measurement.angle_rad[i] = x_[kPhi + i] + load_.angle_noise_rad()[i];
        s.measurement.rate_rad_s[i] = x_[kPhiDot + i] + load_.rate_noise_rad_s()[i];
      } else {
        s.measurement.angle_rad[i] = x_[kPhi + i];
        s.measurement.rate_rad_s[i] = x_[kPhiDot + i];
      }
    }
    s.command = controller_.step(s.measurement, s.reference);
    s.allocation = allocate(vehicle_.rotors, s.command.wrench);
    input_.wrench = s.allocation.applied;
    input_.gyro_speed_rad_s = s.allocation.gyro_speed_rad_s;
    s.state = x_;
    plant()(x_, s.state_rate, t);
    s.load = load_at(t);
    for (int i = 0; i < 3; ++i) {
      s.f_true[i] = s.state_rate[kPhiDot + i] - setup_.adrc[i].eso.b0 * s.command.axis[i].torque_Nm;
    }
    return s;
  }

  /// Integrates the plant over [t_k, t_k + T] with the input of begin_sample() held, and moves
  /// to sample k + 1. Throws NumericalFailure if the (double-only) adaptive stepper fails.
  void finish_sample() {
    if (!in_sample_)
      throw InvalidInput("ClosedLoopStepper: finish_sample() without begin_sample()");
    in_sample_ = false;
    const double T = setup_.sample_period_s;
    if constexpr (kIsDouble) {
      integrate_interval(setup_.integrator, plant(), x_, sample_.t_s, T, &sample_.state_rate);
    } else {
      integrate_interval_rk4(setup_.integrator.substeps, plant(), x_, sample_.t_s, T,
                             &sample_.state_rate);
    }
    ++k_;
  }

  /// One whole sample: begin_sample() then finish_sample(); returns the observables at t_k.
  ClosedLoopSampleOf<S> step() {
    ClosedLoopSampleOf<S> s = begin_sample();
    finish_sample();
    return s;
  }

  /// The plant state: x(t_k) before begin_sample() of sample k (and until finish_sample()).
  const PlantState<S>& state() const { return x_; }
  /// The index k of the next (or current) sample.
  long sample_index() const { return k_; }
  const ClosedLoopSetup& setup() const { return setup_; }
  /// The plant's parameters (the scenario's vehicle after mismatch).
  const VehicleParams& vehicle() const { return vehicle_; }
  const FlightControllerOf<S>& controller() const { return controller_; }

 private:
  /// What the loop takes its external load from, and what makes it.
  using LoadSource = std::conditional_t<kIsDouble, DisturbanceModel, ExternalLoadFunction<S>>;
  using LoadArgument =
      std::conditional_t<kIsDouble, const DisturbanceSeries*, ExternalLoadFunction<S>>;
  struct Private {};
  using PlantLoad = std::conditional_t<kIsDouble, DisturbanceModelLoad, ExternalLoadFunctionRef<S>>;

  static const ClosedLoopSetup& validated(const ClosedLoopSetup& setup) {
    setup.validate();
    return setup;
  }

  /// Members in the order the simulator has always made them: the set-up is validated first,
  /// then the controller, the reference and the disturbance model (which checks the added
  /// series) are made.
  ClosedLoopStepperOf(const ClosedLoopSetup& setup, const PlantState<S>& initial, LoadArgument load,
                      Private)
      : setup_(validated(setup)),
        vehicle_(true_vehicle(setup_)),
        controller_(flight_controller_params(setup_), make_attitude_of<S>(setup_)),
        reference_(setup_.reference),
        load_(make_load(setup_, std::move(load))),
        x_(initial) {}

  static LoadSource make_load(const ClosedLoopSetup& setup, LoadArgument load) {
    if constexpr (kIsDouble) {
      return DisturbanceModel(setup.disturbance, setup.sample_period_s, load);
    } else {
      (void)setup;
      return load;
    }
  }

  /// The held-input plant over the current interval (made on use: it points into *this).
  HeldInputPlantOf<S, PlantLoad> plant() const { return {&vehicle_, PlantLoad{&load_}, input_}; }

  ExternalLoadOf<S> load_at(double t) const {
    if constexpr (kIsDouble) {
      return {load_.force_N(t), load_.torque_Nm(t)};
    } else {
      if (!load_) return {};
      return load_(t);
    }
  }

  ClosedLoopSetup setup_;
  VehicleParams vehicle_;
  FlightControllerOf<S> controller_;
  ReferenceGenerator reference_;
  LoadSource load_;
  PlantState<S> x_;
  PlantInput<S> input_{};
  ClosedLoopSampleOf<S> sample_{};
  long k_ = 0;
  bool in_sample_ = false;
};
using ClosedLoopStepper = ClosedLoopStepperOf<double>;

}  // namespace qc
