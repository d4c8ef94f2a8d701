// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Integrates the plant over one sample period with the controller's outputs held (zero-order
/// hold), with Boost.Odeint: fixed-step RK4 with `substeps` steps (default), or the
/// error-controlled Dormand-Prince 5(4) stepper (`double` only). The held-input plant and the
/// RK4 stepper are templates of the scalar, so that the sampled-data loop
/// (sim/closed_loop_stepper.h) runs on `double`, AD and intervals.

#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <functional>
#include <string>

#include "quadcert/model/plant.h"
#include "quadcert/sim/disturbance.h"

namespace qc {

/// How the plant is integrated between controller samples.
enum class IntegratorMethod { kRk4, kDopri5 };
IntegratorMethod parse_integrator_method(const std::string& name);
std::string to_string(IntegratorMethod method);

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kRk4;
  int substeps = 1;       ///< RK4 steps per sample period (fixed step T/substeps)
  double abs_tol = 1e-9;  ///< dopri5 absolute tolerance
  double rel_tol = 1e-9;  ///< dopri5 relative tolerance
  void validate(const std::string& prefix = "integrator") const;
  /// Field-by-field equality (used by the scenario round-trip tests).
  bool operator==(const IntegratorOptions&) const = default;
};

/// The external force and torque acting on the plant at one time, on scalar `S`: the earth-frame
/// force [N] and the body torque about roll, pitch, yaw [N·m] of model/plant.h's PlantInput.
template <class S>
struct ExternalLoadOf {
  std::array<S, 3> force_N{};
  std::array<S, 3> torque_Nm{};
};

/// A time-varying external load on scalar `S`: t [s] -> force and torque. An empty function
/// means none. On a set-valued scalar it returns enclosures of the load over the analysis' set
/// of disturbances at t (or over an interval of times around t: the caller's choice).
template <class S>
using ExternalLoadFunction = std::function<ExternalLoadOf<S>(double t_s)>;

/// The simulator's disturbance model (sim/disturbance.h) as a load source: force_N(t) and
/// torque_Nm(t) of the model, or none when the pointer is null.
struct DisturbanceModelLoad {
  DisturbanceModelLoad(const DisturbanceModel* m = nullptr) : model(m) {}  // NOLINT: implicit
  const DisturbanceModel* model;  ///< not owned; may be null (no external force or torque)
  explicit operator bool() const { return model != nullptr; }
  ExternalLoadOf<double> operator()(double t_s) const {
    return {model->force_N(t_s), model->torque_Nm(t_s)};
  }
};

/// The plant (1)-(6) as an Odeint system on scalar `S`: operator()(x, dxdt, t) with the held
/// input (wrench and Ω_r of the allocation, held over the interval: zero-order hold) and the
/// time-varying external load. `Load` is a callable t -> ExternalLoadOf<S> that converts to
/// bool (false: no load): DisturbanceModelLoad on `double`, ExternalLoadFunction<S> on any
/// scalar.
template <class S, class Load>
struct HeldInputPlantOf {
  const VehicleParams* vehicle;
  Load load;            ///< the external force and torque over the interval
  PlantInput<S> input;  ///< wrench and Ω_r held over the interval
  void operator()(const PlantState<S>& x, PlantState<S>& dxdt, double t) const {
    if (!load) {
      plant_rhs(*vehicle, x, input, dxdt);
      return;
    }
    PlantInput<S> in = input;
    const ExternalLoadOf<S> l = load(t);
    in.force_N = l.force_N;
    in.torque_Nm = l.torque_Nm;
    plant_rhs(*vehicle, x, in, dxdt);
  }
};

/// The simulator's plant: `double`, with the scenario's disturbance model.
using HeldInputPlant = HeldInputPlantOf<double, DisturbanceModelLoad>;

/// Fixed-step RK4 (Boost.Odeint runge_kutta4) of `plant` on scalar `S`: advances `x` from t to
/// t + dt in `substeps` steps of dt/substeps. `dxdt_at_start`, if given, is plant(x, t) already
/// evaluated by the caller: it is the first stage of the first step instead of evaluating it
/// again (bit-identical). On an interval scalar the result encloses this RK4 map of every point
/// of `x` (the RK4 arithmetic evaluated on intervals), not the exact flow of the ODE: the
/// truncation error of RK4 is not bounded here.
template <class S, class Plant>
void integrate_interval_rk4(int substeps, const Plant& plant, PlantState<S>& x, double t_s,
                            double dt_s, const PlantState<S>* dxdt_at_start = nullptr) {
  boost::numeric::odeint::runge_kutta4<PlantState<S>> stepper;
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    if (i == 0 && dxdt_at_start != nullptr) {
      stepper.do_step(plant, x, *dxdt_at_start, t_s, h);
    } else {
      stepper.do_step(plant, x, t_s + i * h, h);
    }
  }
}

/// Advances `x` from t to t + dt with `options.method` (`double` only: the dopri5 path is the
/// error-controlled stepper, which needs comparisons of error norms and stays on `double`; RK4
/// is integrate_interval_rk4 on any scalar). `dxdt_at_start` as in integrate_interval_rk4 (used
/// by RK4 only). Throws NumericalFailure if the adaptive stepper fails.
void integrate_interval(const IntegratorOptions& options, const HeldInputPlant& plant,
                        PlantState<double>& x, double t_s, double dt_s,
                        const PlantState<double>* dxdt_at_start = nullptr);

}  // namespace qc
