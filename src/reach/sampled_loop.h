// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Validated reachable sets of the paper's sampled-data closed loop (issue 18, the loop that
/// flies): the plant (1)-(6) with the rotors between samples, the zero-order hold at T, and at
/// each sample the whole controller of Figure 1 (position laws (9)-(10), target angles
/// (11)-(12), PD outer loop (24), NLSEF (20), fal-ESO (16)-(17)), the allocation and the rotor
/// clamp. For every initial state of a box and every external force (and torque) with
/// |F_i(t)| <= F̄_i at every instant, the true state lies at every sample in the sample's
/// zonotope and over every sample interval in its box. No sampled value enters.
///
/// The set is one zonotope in R^26 of the loop's whole state (layout: SampledLoopState):
/// the 12 plant states, per attitude axis the ESO state (z1, z2) and the previous target
/// ρ[k-1] the outer loop differentiates, and the five held inputs (applied thrust, three
/// applied torques, Ω_r). One sample is two maps of that zonotope:
///  1. The controller's sample map g: (x, z, ρ[k-1], ·) ↦ (x, z[k+1], ρ[k], held inputs): the
///     project's one FlightControllerOf<S> (restored to the state variables) and allocate<S>
///     (model/rotors.h), evaluated on qc::AffineForm (core/affine_form.h) over the zonotope's
///     generators. The image's forms are the next zonotope (their private radii as axis-aligned
///     generators), so every first-order correlation is kept: (ρ[k] - ρ[k-1])/T of the outer
///     loop is as narrow as the targets' true difference to first order. fal, the clamp and
///     the yaw wrap have affine overloads (model/fal_affine.h, model/rotors.h,
///     control/outer_loop.h); the allocation uses, on set scalars, the real-number identities
///     "mixing∘inverse = id" and Ω_r = (w2 - w1)/(Ω1 + Ω2) + (w4 - w3)/(Ω3 + Ω4), free of the
///     1/k_f sensitivity of Σw that would not cancel between four square roots.
///  2. The flow over [t_k, t_k + T] of (1)-(6) with the held inputs as constant states
///     (plant_rhs of model/plant.h, the same functor the simulator integrates), and the force
///     (torque) bound as a differential inclusion: reach/flowpipe.h flowpipe_step.
/// The same sample map also gives enclosures of the per-sample observables: the position
/// errors, per axis ζ = v - z1, e1 = z1 - x1 and e2 = z2 - f (f the true total disturbance at
/// t_k, as sim/closed_loop_stepper.h defines it), the rotor speeds and the applied thrust.
/// Generators beyond max_generators are reduced by Girard's method (reach/flowpipe.h).
/// The enclosure is of the loop in real arithmetic: the double simulator's rounding (about
/// 1e-15 in the allocation's round trip) is not part of it.
///
/// What limits it (measured by benchmarks/reach_bench BM_SampledLoopReach; README "The sampled
/// loop as a reach system"): from boxes about paper-sim's start of 1e-4 to 1e-3 of the issue's
/// (±0.05 m, ±0.05 m/s, ±1°, ±0.05 rad/s) the enclosure is tight for the first 0.1-0.2 s and
/// then grows by about 2x per 25 ms until an interval operation fails, at 0.28-0.64 s; from
/// the box it stops in its first samples. Two causes, both measured: (a) the wrapping
/// of the order reduction (600 generators instead of 200 carry the 1e-3 box from 0.28 s to
/// 0.64 s): the observer rows of the sampled map (β2·T = 29) are ~30x the others, so an
/// axis-aligned box of the reduced generators is amplified at every sample; an orthonormal
/// (Lohner) frame of the mapped parallelotope was tried and wrapped worse (the frame's columns
/// align with the dominant mode within 20 samples); (b) the NLSEF's fal has its linear zone at
/// |ζ| <= δ2 = 0.01 rad/s with slope δ2^(σ-1) = 10 and 0.5·|ζ|^(-1/2) outside, so an
/// enclosure whose ζ band straddles the kink is linearised with a slope range of [2.2, 10]
/// (ζ band 0.05): its first-order remainder dominates once the band is a few δ2 wide, as does
/// the quadratic part of the target angles over the box, divided by T in the outer loop's
/// difference quotient. A second-order set (Taylor models, polynomial zonotopes) and a
/// reduction in the loop's own modal frame are the next steps.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/control/flight_controller.h"
#include "quadcert/core/affine_form.h"
#include "quadcert/core/interval.h"
#include "quadcert/core/interval_jet.h"
#include "quadcert/model/fal_affine.h"
#include "quadcert/model/plant.h"
#include "quadcert/model/rotors.h"
#include "quadcert/reach/flowpipe.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// Layout of the loop's state vector (the zonotope's coordinates).
struct SampledLoopState {
  static constexpr std::size_t kPlant = 0;  ///< the 12 plant states (model/plant.h StateIndex)
  /// Per attitude axis i: z1 at kController + 3i, z2 at + 1, ρ[k-1] at + 2.
  static constexpr std::size_t kController = 12;
  static constexpr std::size_t kHeld = 21;  ///< applied thrust, torques M1..M3, Ω_r
  static constexpr std::size_t kSize = 26;
  static std::size_t z1(int axis) { return kController + 3 * std::size_t(axis); }
  static std::size_t z2(int axis) { return kController + 3 * std::size_t(axis) + 1; }
  static std::size_t previous_target(int axis) { return kController + 3 * std::size_t(axis) + 2; }
  /// The name of coordinate i ("x_m", "z1_roll", "held_thrust_N", ...).
  static std::string name(std::size_t i);
};

/// The per-sample observables the sample map encloses (index into SampledLoopSample::outputs).
enum SampledLoopOutput : int {
  kLoopErrorX = 0,  ///< x - x^d at t_k [m]
  kLoopErrorY,
  kLoopErrorZ,
  kLoopZetaRoll,  ///< ζ = v - z1[k] per axis [rad/s]
  kLoopZetaPitch,
  kLoopZetaYaw,
  kLoopE1Roll,  ///< e1 = z1[k] - x1(t_k) per axis [rad/s]
  kLoopE1Pitch,
  kLoopE1Yaw,
  kLoopE2Roll,  ///< e2 = z2[k] - f(t_k) per axis [rad/s²]
  kLoopE2Pitch,
  kLoopE2Yaw,
  kLoopRotor1,  ///< Ω_i after the clamp [rad/s]
  kLoopRotor2,
  kLoopRotor3,
  kLoopRotor4,
  kLoopThrust,  ///< applied thrust [N]
  kLoopMapOutputs
};
/// The observable's name as a specification names it ("position_error_x_m", "e1_roll", ...).
std::string sampled_loop_output_name(int output);

/// What the analysis assumes and how hard it works.
struct SampledLoopReachOptions {
  /// The loop: vehicle, gains, T, reference, target-angle form, integrator (not used: the
  /// flow is validated), the vehicle mismatch of disturbance.mismatch; its forces, torques
  /// and noise are not used (the bounds below replace them). ADRC only.
  ClosedLoopSetup setup = paper_sim_setup();
  /// Half-widths of the initial box about setup.initial: position [m], velocity [m/s],
  /// angles [rad], rates [rad/s] (the ESO starts at z = 0 as in the simulator, so its
  /// initial errors e1 = -x1, e2 = -f range with the box).
  std::array<double, 3> position_half_width_m{0.05, 0.05, 0.05};
  std::array<double, 3> velocity_half_width_m_s{0.05, 0.05, 0.05};
  std::array<double, 3> angle_half_width_rad{0.0174532925199432957, 0.0174532925199432957,
                                             0.0174532925199432957};
  std::array<double, 3> rate_half_width_rad_s{0.05, 0.05, 0.05};
  std::array<double, 3> force_bound_N{0.1, 0.1, 0.1};    ///< |F_i(t)| <= this, earth frame
  std::array<double, 3> torque_bound_Nm{0.0, 0.0, 0.0};  ///< |torque_i(t)| <= this
  double horizon_s = 2.0;
  int flow_steps_per_sample = 1;  ///< Taylor steps over one sample period
  int max_generators = 200;       ///< zonotope order limit (Girard reduction beyond)
  double max_width = 1e3;         ///< stop (incomplete) when a coordinate's box is wider
  /// Throws InvalidInput naming the key and the allowed range.
  void validate() const;
};

/// What is known of sample k.
struct SampledLoopSample {
  double t_s = 0.0;
  std::array<Interval, SampledLoopState::kSize> state{};   ///< hull of the zonotope at t_k
  std::array<Interval, kLoopMapOutputs> outputs{};         ///< observables at t_k
  std::array<Interval, kStateSize> plant_over_interval{};  ///< plant box over [t_k, t_k+1]
  std::size_t generators = 0;                              ///< zonotope order after the sample
};

/// The result: complete when the horizon was reached.
struct SampledLoopReach {
  std::vector<SampledLoopSample> samples;
  bool complete = false;
  std::string stopped_because;
  Zonotope<SampledLoopState::kSize> final_set;
};

/// The initial zonotope of `o` (the box about setup.initial, ESO and held inputs zero).
Zonotope<SampledLoopState::kSize> sampled_loop_initial_set(const SampledLoopReachOptions& o);

/// The validated reachable sets (file comment). Stops early, incomplete, when an enclosure is
/// not found or exceeds max_width, an interval operation leaves its domain, or on an interrupt.
/// Throws InvalidInput for invalid options or a PID controller.
SampledLoopReach reach_sampled_loop(const SampledLoopReachOptions& o);

}  // namespace qc
