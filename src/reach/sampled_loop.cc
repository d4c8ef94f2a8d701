// SPDX-License-Identifier: MIT
#include "quadcert/reach/sampled_loop.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/sim/closed_loop_stepper.h"
#include "quadcert/sim/reference.h"

namespace qc {

namespace {

using L = SampledLoopState;
constexpr std::size_t kN = L::kSize;
constexpr std::size_t kOut = kLoopMapOutputs;
constexpr std::size_t kOrder = 4;  // Taylor order of the flow over one step (T = 1 ms: h^5)

/// What the sample map needs besides the state.
struct LoopContext {
  const ClosedLoopSetup* setup;
  FlightControllerParams controller;
  VehicleParams vehicle;  // the plant's (after mismatch)
  std::array<double, 3> torque_bound_Nm;
};

template <class S>
struct MapOut {
  std::array<S, kN> next;
  std::array<S, kOut> outputs;
};

/// The controller's sample map and the observables at t_k (file comment of the header, 1.),
/// on scalar S: the project's FlightControllerOf<S> restored to the state variables of x,
/// then allocate<S>. `started` is false at the first sample (the outer loop has no previous
/// target, as in the simulator).
template <class S>
MapOut<S> sample_map(const LoopContext& c, const std::array<S, kN>& x, const FlightReference& r,
                     bool started) {
  FlightControllerOf<S> controller(c.controller, make_attitude_of<S>(*c.setup));
  auto* adrc = controller.attitude().adrc();
  for (int i = 0; i < 3; ++i) {
    if (started) {
      adrc->axis(i).restore(x[L::z1(i)], x[L::z2(i)], x[L::previous_target(i)]);
    } else {
      adrc->axis(i).reset(x[L::z1(i)], x[L::z2(i)]);
    }
  }
  FlightMeasurementOf<S> m;
  PlantState<S> plant;
  for (std::size_t j = 0; j < std::size_t(kStateSize); ++j) plant[j] = x[L::kPlant + j];
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = plant[kX + i];
    m.velocity_m_s[i] = plant[kVx + i];
    m.angle_rad[i] = plant[kPhi + i];
    m.rate_rad_s[i] = plant[kPhiDot + i];
  }
  const FlightCommandOf<S> cmd = controller.step(m, r);
  const AllocationOf<S> a = allocate(c.vehicle.rotors, cmd.wrench);
  MapOut<S> o{x, {}};
  for (int i = 0; i < 3; ++i) {
    const auto& axis = adrc->axis(i);
    o.next[L::z1(i)] = axis.eso().z1();
    o.next[L::z2(i)] = axis.eso().z2();
    o.next[L::previous_target(i)] = axis.outer().previous_target_rad();
  }
  o.next[L::kHeld] = a.applied.thrust_N;
  for (int i = 0; i < 3; ++i) o.next[L::kHeld + 1 + i] = a.applied.torque_Nm[i];
  o.next[L::kHeld + 4] = a.gyro_speed_rad_s;
  // The observables (sim/closed_loop_stepper.h's definitions at t_k).
  PlantInput<S> in;
  in.wrench = a.applied;
  in.gyro_speed_rad_s = a.gyro_speed_rad_s;
  PlantState<S> rate;
  plant_rhs(c.vehicle, plant, in, rate);
  for (int i = 0; i < 3; ++i) {
    o.outputs[kLoopErrorX + i] = plant[kX + i] - S(r.position_m[i]);
    const auto& ax = cmd.axis[i];
    o.outputs[kLoopZetaRoll + i] = ax.rate_ref_rad_s - ax.z1;
    o.outputs[kLoopE1Roll + i] = ax.z1 - plant[kPhiDot + i];
    const double tb = c.torque_bound_Nm[i];
    const S external =
        tb > 0.0 ? S(Interval(-tb, tb) / Interval(c.vehicle.inertia_kg_m2[i])) : S(0.0);
    const S f = rate[kPhiDot + i] + external - c.setup->adrc[i].eso.b0 * ax.torque_Nm;
    o.outputs[kLoopE2Roll + i] = ax.z2 - f;
  }
  for (int j = 0; j < 4; ++j) o.outputs[kLoopRotor1 + j] = a.speed_rad_s[j];
  o.outputs[kLoopThrust] = a.applied.thrust_N;
  return o;
}

/// The flow between samples: (1)-(6) with the held inputs as constant states.
struct HeldInputFlow {
  const VehicleParams* vehicle;
  template <class S>
  std::array<S, kN> operator()(const std::array<S, kN>& x) const {
    PlantState<S> s;
    for (std::size_t j = 0; j < std::size_t(kStateSize); ++j) s[j] = x[L::kPlant + j];
    PlantInput<S> in;
    in.wrench.thrust_N = x[L::kHeld];
    for (int i = 0; i < 3; ++i) in.wrench.torque_Nm[i] = x[L::kHeld + 1 + i];
    in.gyro_speed_rad_s = x[L::kHeld + 4];
    for (int i = 0; i < 3; ++i) {
      in.force_N[i] = S(0.0);
      in.torque_Nm[i] = S(0.0);
    }
    PlantState<S> ds;
    plant_rhs(*vehicle, s, in, ds);
    std::array<S, kN> d;
    for (std::size_t j = 0; j < kN; ++j) d[j] = S(0.0);
    for (std::size_t j = 0; j < std::size_t(kStateSize); ++j) d[L::kPlant + j] = ds[j];
    return d;
  }
};

/// The zonotope of affine forms over the same m symbols: centre and generator j per
/// coordinate, and each form's private radius as an axis-aligned generator.
template <std::size_t R>
Zonotope<R> zonotope_of(const std::array<AffineForm, R>& forms, std::size_t m) {
  Zonotope<R> z;
  z.generators.assign(m, std::array<double, R>{});
  for (std::size_t i = 0; i < R; ++i) {
    z.center[i] = forms[i].centre();
    for (std::size_t j = 0; j < m; ++j) z.generators[j][i] = forms[i].coefficient(j);
  }
  for (std::size_t i = 0; i < R; ++i) {
    if (forms[i].private_radius() > 0.0) {
      std::array<double, R> e{};
      e[i] = forms[i].private_radius();
      z.generators.push_back(e);
    }
  }
  return z;
}

void require(bool ok, const std::string& key, double value, const std::string& range) {
  if (!ok) {
    throw InvalidInput("reach." + key + " = " + std::to_string(value) + ": must be " + range);
  }
}

}  // namespace

std::string SampledLoopState::name(std::size_t i) {
  static const char* plant[] = {
      "x_m",      "y_m",       "z_m",     "vx_m_s",          "vy_m_s",           "vz_m_s",
      "roll_rad", "pitch_rad", "yaw_rad", "roll_rate_rad_s", "pitch_rate_rad_s", "yaw_rate_rad_s"};
  static const char* held[] = {"held_thrust_N", "held_torque_roll_Nm", "held_torque_pitch_Nm",
                               "held_torque_yaw_Nm", "held_gyro_speed_rad_s"};
  if (i < kController) return plant[i];
  if (i < kHeld) {
    const std::size_t a = (i - kController) / 3, r = (i - kController) % 3;
    static const char* what[] = {"z1_", "z2_", "previous_target_"};
    return std::string(what[r]) + axis_name(int(a));
  }
  if (i < kSize) return held[i - kHeld];
  throw InvalidInput("SampledLoopState::name: index " + std::to_string(i) + " out of range");
}

std::string sampled_loop_output_name(int output) {
  static const char* names[] = {"position_error_x_m",
                                "position_error_y_m",
                                "position_error_z_m",
                                "zeta_roll",
                                "zeta_pitch",
                                "zeta_yaw",
                                "e1_roll",
                                "e1_pitch",
                                "e1_yaw",
                                "e2_roll",
                                "e2_pitch",
                                "e2_yaw",
                                "rotor_speed_1",
                                "rotor_speed_2",
                                "rotor_speed_3",
                                "rotor_speed_4",
                                "thrust_N"};
  if (output < 0 || output >= kLoopMapOutputs) {
    throw InvalidInput("sampled_loop_output_name: " + std::to_string(output) + " out of range");
  }
  return names[output];
}

void SampledLoopReachOptions::validate() const {
  setup.validate();
  if (setup.controller != AttitudeControllerKind::kAdrc) {
    throw InvalidInput("reach of the sampled loop: controller = \"" + to_string(setup.controller) +
                       "\": only \"adrc\" is supported");
  }
  for (int i = 0; i < 3; ++i) {
    const std::string ax = std::to_string(i);
    require(position_half_width_m[i] >= 0.0 && position_half_width_m[i] <= 10.0,
            "position_half_width_m[" + ax + "]", position_half_width_m[i], "in [0, 10]");
    require(velocity_half_width_m_s[i] >= 0.0 && velocity_half_width_m_s[i] <= 10.0,
            "velocity_half_width_m_s[" + ax + "]", velocity_half_width_m_s[i], "in [0, 10]");
    require(angle_half_width_rad[i] >= 0.0 && angle_half_width_rad[i] <= 0.5,
            "angle_half_width_rad[" + ax + "]", angle_half_width_rad[i], "in [0, 0.5]");
    require(rate_half_width_rad_s[i] >= 0.0 && rate_half_width_rad_s[i] <= 10.0,
            "rate_half_width_rad_s[" + ax + "]", rate_half_width_rad_s[i], "in [0, 10]");
    require(force_bound_N[i] >= 0.0 && force_bound_N[i] <= 100.0, "force_bound_N[" + ax + "]",
            force_bound_N[i], "in [0, 100]");
    require(torque_bound_Nm[i] >= 0.0 && torque_bound_Nm[i] <= 10.0, "torque_bound_Nm[" + ax + "]",
            torque_bound_Nm[i], "in [0, 10]");
  }
  require(horizon_s > 0.0 && horizon_s / setup.sample_period_s <= 1e6, "horizon_s", horizon_s,
          "> 0 with at most 1e6 samples");
  require(flow_steps_per_sample >= 1 && flow_steps_per_sample <= 1000, "flow_steps_per_sample",
          flow_steps_per_sample, "in [1, 1000]");
  require(max_generators >= 1 && max_generators <= 10000, "max_generators", max_generators,
          "in [1, 10000]");
  require(max_width > 0.0, "max_width", max_width, "> 0");
}

Zonotope<SampledLoopState::kSize> sampled_loop_initial_set(const SampledLoopReachOptions& o) {
  std::array<Interval, kN> box;
  for (auto& b : box) b = Interval(0.0);
  const PlantState<double> x0 = initial_plant_state(o.setup.initial);
  for (int i = 0; i < 3; ++i) {
    const auto around = [&](int j, double r) {
      box[L::kPlant + j] = Interval(x0[j]) + Interval(-r, r);
    };
    around(kX + i, o.position_half_width_m[i]);
    around(kVx + i, o.velocity_half_width_m_s[i]);
    around(kPhi + i, o.angle_half_width_rad[i]);
    around(kPhiDot + i, o.rate_half_width_rad_s[i]);
  }
  return Zonotope<kN>::of_box(box);
}

SampledLoopReach reach_sampled_loop(const SampledLoopReachOptions& o) {
  o.validate();
  const ClosedLoopSetup& setup = o.setup;
  const LoopContext c{&setup, flight_controller_params(setup), true_vehicle(setup),
                      o.torque_bound_Nm};
  const double T = setup.sample_period_s;
  const double h = T / o.flow_steps_per_sample;
  std::array<double, kN> eps{};
  for (int i = 0; i < 3; ++i) {
    eps[L::kPlant + kVx + i] = (Interval(o.force_bound_N[i]) / Interval(c.vehicle.mass_kg)).hi();
    eps[L::kPlant + kPhiDot + i] =
        (Interval(o.torque_bound_Nm[i]) / Interval(c.vehicle.inertia_kg_m2[i])).hi();
  }
  const auto consts = FlowStepConstants<kN, kOrder>::make(h, eps);
  FlowpipeOptions fo;
  fo.step_s = h;
  fo.horizon_s = o.horizon_s;
  fo.max_generators = o.max_generators;
  fo.max_width = o.max_width;
  fo.apriori_plain_iterations = 6;  // the plant's chain torque -> rate -> angle -> v -> x
  const HeldInputFlow flow{&c.vehicle};

  SampledLoopReach out;
  Zonotope<kN> z = sampled_loop_initial_set(o);
  ReferenceGenerator reference(setup.reference);
  const long samples = static_cast<long>(std::ceil(o.horizon_s / T - 1e-9));
  try {
    for (long k = 0; k < samples; ++k) {
      if (interrupt_requested()) {
        out.stopped_because = "interrupted";
        break;
      }
      SampledLoopSample s;
      s.t_s = double(k) * T;
      s.state = z.hull();
      const FlightReference r = reference.at(s.t_s);
      // 1. The sample map on the affine forms of the zonotope's coordinates.
      std::array<AffineForm, kN> forms;
      for (std::size_t i = 0; i < kN; ++i) {
        forms[i] = AffineForm::of(z.center[i], z.generators, i);
      }
      const MapOut<AffineForm> image = sample_map<AffineForm>(c, forms, r, k > 0);
      for (std::size_t i = 0; i < kOut; ++i) s.outputs[i] = image.outputs[i].range();
      z = zonotope_of(image.next, z.generators.size());
      reduce_order(z, 0, o.max_generators);
      // 2. The flow over the sample period with the inputs held.
      bool failed = false;
      for (int j = 0; j < o.flow_steps_per_sample && !failed; ++j) {
        std::array<Interval, kN> over;
        const double t0 = s.t_s + double(j) * h;
        out.stopped_because = flowpipe_step<kN, kOrder>(flow, z, consts, fo, t0, over);
        failed = !out.stopped_because.empty();
        if (failed) break;
        reduce_order(z, 0, o.max_generators);
        for (std::size_t q = 0; q < std::size_t(kStateSize); ++q) {
          s.plant_over_interval[q] =
              j == 0 ? over[L::kPlant + q] : hull(s.plant_over_interval[q], over[L::kPlant + q]);
        }
      }
      if (failed) break;
      s.generators = z.generators.size();
      bool too_wide = false;
      for (const Interval& b : s.plant_over_interval)
        too_wide = too_wide || !(b.width() <= o.max_width);
      out.samples.push_back(s);
      if (too_wide) {
        out.stopped_because =
            "an enclosure wider than max_width at t = " + std::to_string(double(k + 1) * T);
        break;
      }
    }
  } catch (const NumericalFailure& e) {
    out.stopped_because = std::string("interval failure: ") + e.what();
  }
  out.final_set = z;
  out.complete = out.stopped_because.empty() && static_cast<long>(out.samples.size()) == samples;
  return out;
}

}  // namespace qc
