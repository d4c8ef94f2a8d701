// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A user's attitude controller through quadcert's extension point (quadcert/control/
/// user_attitude.h): linear ADRC with a bandwidth-parameterised linear ESO (Gao 2003), per
/// axis behind the paper's PD outer loop (24) (qc::OuterLoopPd, reused as it is):
///
///   v = (24)(ρ, angle, rate)                            rate reference [rad/s]
///   u[k] = (ω_c·(v - z1[k]) - z2[k]) / b0               torque [N·m]
///   z1[k+1] = z1 + T·(z2 + b0·u[k] + β1·(y - z1))       y the measured rate [rad/s]
///   z2[k+1] = z2 + T·β2·(y - z1)                        β1 = 2ω_o, β2 = ω_o²
///
/// the timing of the paper's ESO (command from z[k], then the forward-Euler update with the
/// applied command). With the observer converged and b0 = 1/I exact, the rate loop is
/// ω' = ω_c·(v - ω): first order with time constant 1/ω_c, 10-90 % rise time ln 9 / ω_c.
/// The discrete error map of the observer, e[k+1] = (I + T·A)e[k] with A = [[-β1, 1], [-β2, 0]],
/// has the double eigenvalue 1 - T·ω_o: stable for 0 < ω_o·T < 2.
///
/// Used by examples/consumer/ladrc_circle.cc (against the installed package) and by
/// tests/control/user_attitude_test.cc (the same code, end to end).

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "quadcert/control/outer_loop.h"
#include "quadcert/control/user_attitude.h"
#include "quadcert/core/error.h"

namespace example {

/// Gains of one axis of the linear ADRC.
struct LinearAdrcAxisGains {
  double observer_bandwidth_rad_s = 100.0;   ///< ω_o: β1 = 2ω_o, β2 = ω_o² [rad/s]
  double controller_bandwidth_rad_s = 25.0;  ///< ω_c: the rate loop's bandwidth [rad/s]
  double b0 = 500.0;                         ///< estimate of 1/I [1/(kg·m²)]
  qc::OuterLoopGains outer{};                ///< (24): p, T_D
};

/// The paper's outer-loop gains of Table 2 (roll, pitch p = 1; yaw p = 10; T_D = 0.1 s) with
/// ω_o = 100 rad/s, ω_c = 25 rad/s and b0 = 500 on every axis.
inline std::array<LinearAdrcAxisGains, 3> default_linear_adrc_gains() {
  std::array<LinearAdrcAxisGains, 3> g{};
  g[2].outer.kp = 10.0;
  return g;
}

/// One axis: the outer loop (24), the linear ESO and the linear control law.
class LinearAdrcAxis {
 public:
  LinearAdrcAxis(const LinearAdrcAxisGains& g, double sample_period_s, bool wrap_angle)
      : g_(g), T_(sample_period_s), outer_(g.outer, sample_period_s, wrap_angle) {
    qc::require_positive("linear_adrc.observer_bandwidth_rad_s", g.observer_bandwidth_rad_s);
    qc::require_positive("linear_adrc.controller_bandwidth_rad_s", g.controller_bandwidth_rad_s);
    qc::require_positive("linear_adrc.b0", g.b0);
    qc::require(g.observer_bandwidth_rad_s * sample_period_s < 2.0,
                "linear_adrc.observer_bandwidth_rad_s", g.observer_bandwidth_rad_s,
                "below 2 / T (the discrete observer's eigenvalue 1 - T·ω_o inside the unit "
                "circle)");
  }
  void reset() {
    outer_.reset();
    z1_ = 0.0;
    z2_ = 0.0;
  }
  qc::AxisCommand step(const qc::AxisMeasurement& m) {
    return step_rate(outer_.step(m.target_rad, m.angle_rad, m.rate_rad_s), m.rate_rad_s);
  }
  /// The inner loop alone, for rate reference v.
  qc::AxisCommand step_rate(double v, double measured_rate_rad_s) {
    qc::AxisCommand c;
    c.rate_ref_rad_s = v;
    c.z1 = z1_;
    c.z2 = z2_;
    c.torque_Nm = (g_.controller_bandwidth_rad_s * (v - z1_) - z2_) / g_.b0;
    const double wo = g_.observer_bandwidth_rad_s;
    const double e = measured_rate_rad_s - z1_;
    const double z1 = z1_ + T_ * (z2_ + g_.b0 * c.torque_Nm + 2.0 * wo * e);
    z2_ += T_ * wo * wo * e;
    z1_ = z1;
    return c;
  }

 private:
  LinearAdrcAxisGains g_;
  double T_;
  qc::OuterLoopPd outer_;
  double z1_ = 0.0;
  double z2_ = 0.0;
};

/// The three axes as a qc::UserAttitudeController (yaw's angle error wrapped, as the paper's).
class LinearAdrc final : public qc::UserAttitudeController {
 public:
  LinearAdrc(const std::array<LinearAdrcAxisGains, 3>& g, double sample_period_s)
      : axes_{LinearAdrcAxis(g[0], sample_period_s, false),
              LinearAdrcAxis(g[1], sample_period_s, false),
              LinearAdrcAxis(g[2], sample_period_s, true)} {}
  void reset() override {
    for (auto& a : axes_) a.reset();
  }
  std::array<qc::AxisCommand, 3> step(const std::array<qc::AxisMeasurement, 3>& m) override {
    return {axes_[0].step(m[0]), axes_[1].step(m[1]), axes_[2].step(m[2])};
  }
  std::string name() const override { return "linear-adrc"; }
  std::unique_ptr<qc::UserAttitudeController> clone() const override {
    return std::make_unique<LinearAdrc>(*this);
  }
  bool has_observer() const override { return true; }  // z1, z2 are the linear ESO's

 private:
  std::array<LinearAdrcAxis, 3> axes_;
};

/// The factory a ClosedLoopSetup takes (qc::set_user_controller): a fresh LinearAdrc with
/// gains `g` per run.
inline qc::UserControllerFactory linear_adrc_factory(
    const std::array<LinearAdrcAxisGains, 3>& g = default_linear_adrc_gains()) {
  return {"linear-adrc",
          [g](double sample_period_s) { return std::make_unique<LinearAdrc>(g, sample_period_s); }};
}

}  // namespace example
