// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Integrates the plant over one sample period with the controller's outputs held (zero-order
/// hold), with Boost.Odeint: fixed-step RK4 with `substeps` steps (default), or the
/// error-controlled Dormand-Prince 5(4) stepper.

#include <string>

#include "model/plant.h"
#include "sim/disturbance.h"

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

/// The plant as an Odeint system: operator()(x, dxdt, t) with the held input and the
/// time-varying external force and torque.
struct HeldInputPlant {
  const VehicleParams* vehicle;
  const DisturbanceModel* disturbance;  ///< may be null: no external force or torque
  PlantInput<double> input;             ///< wrench and Ω_r held over the interval
  void operator()(const PlantState<double>& x, PlantState<double>& dxdt, double t) const;
};

/// Advances `x` from t to t + dt. `dxdt_at_start`, if given, is plant(x, t) already evaluated
/// by the caller (the simulator needs it for the true f): RK4 uses it as its first stage
/// instead of evaluating it again; the result is bit-identical. Throws NumericalFailure if the
/// adaptive stepper fails.
void integrate_interval(const IntegratorOptions& options, const HeldInputPlant& plant,
                        PlantState<double>& x, double t_s, double dt_s,
                        const PlantState<double>* dxdt_at_start = nullptr);

}  // namespace qc
