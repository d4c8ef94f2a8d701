// SPDX-License-Identifier: MIT
#include "quadcert/sim/integrator.h"

#include <boost/numeric/odeint.hpp>

#include "quadcert/core/error.h"

namespace qc {

namespace odeint = boost::numeric::odeint;

IntegratorMethod parse_integrator_method(const std::string& name) {
  if (name == "rk4") return IntegratorMethod::kRk4;
  if (name == "dopri5") return IntegratorMethod::kDopri5;
  throw InvalidInput("integrator.method = \"" + name + "\": must be one of \"rk4\", \"dopri5\"");
}

std::string to_string(IntegratorMethod method) {
  return method == IntegratorMethod::kRk4 ? "rk4" : "dopri5";
}

void IntegratorOptions::validate(const std::string& prefix) const {
  require(substeps >= 1 && substeps <= 1000, prefix + ".substeps", substeps, "in [1, 1000]");
  require_positive(prefix + ".abs_tol", abs_tol);
  require_positive(prefix + ".rel_tol", rel_tol);
}

void integrate_interval(const IntegratorOptions& options, const HeldInputPlant& plant,
                        PlantState<double>& x, double t_s, double dt_s,
                        const PlantState<double>* dxdt_at_start) {
  if (options.method == IntegratorMethod::kRk4) {
    integrate_interval_rk4(options.substeps, plant, x, t_s, dt_s, dxdt_at_start);
    return;
  }
  auto stepper = odeint::make_controlled(options.abs_tol, options.rel_tol,
                                         odeint::runge_kutta_dopri5<PlantState<double>>());
  try {
    odeint::integrate_adaptive(stepper, plant, x, t_s, t_s + dt_s, dt_s);
  } catch (const std::exception& e) {
    throw NumericalFailure(std::string("dopri5 integration failed: ") + e.what());
  }
}

}  // namespace qc
