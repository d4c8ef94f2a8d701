// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The ARCH-COMP NLN quadrotor benchmark (QUAD; proofs/arch_quad.md has the model with its
/// sources and their disagreements): a 12-state rigid-body quadrotor (Beard 2008, eqs. 16-19)
/// under PD control of height, roll and pitch, from x1..x6 ∈ [-Δ, Δ], x7..x12 = 0, over 5 s.
/// Specification: height x3 < 1.4 on [0, 5], x3 > 0.9 on [1, 5], x3(5) ∈ [0.98, 1.02]; any
/// other list of bounds on the states over time windows (ReachRequirement) can be decided.
///
/// quadcert's verdict for each Δ (reach_arch_quad): certified from validated flowpipes
/// (reach/flowpipe.h) of pieces of the initial box, split where a piece is undecided;
/// falsified by a simulated trajectory from the box that violates a requirement; otherwise
/// undecided with what stopped it.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "quadcert/core/verdict.h"
#include "quadcert/reach/flowpipe.h"

namespace qc {

/// The benchmark's constants and controller (the ARCH sources' values: proofs/arch_quad.md).
struct ArchQuadParams {
  double gravity_m_s2 = 9.81;
  double body_radius_m = 0.1;       ///< R
  double arm_length_m = 0.5;        ///< l
  double rotor_mass_kg = 0.1;       ///< M_rotor
  double body_mass_kg = 1.0;        ///< M
  double height_setpoint_m = 1.0;   ///< u1
  double roll_setpoint_rad = 0.0;   ///< u2
  double pitch_setpoint_rad = 0.0;  ///< u3
  double height_kp = 10.0;          ///< F = m g - kp (x3 - u1) + kd x6
  double height_kd = 3.0;
  double attitude_kp = 1.0;  ///< τ = -kp (angle - u) - kd rate
  double attitude_kd = 1.0;
  double mass_kg() const { return body_mass_kg + 4.0 * rotor_mass_kg; }
  double jx() const {
    return 0.4 * body_mass_kg * body_radius_m * body_radius_m +
           2.0 * arm_length_m * arm_length_m * rotor_mass_kg;
  }
  double jy() const { return jx(); }
  double jz() const {
    return 0.4 * body_mass_kg * body_radius_m * body_radius_m +
           4.0 * arm_length_m * arm_length_m * rotor_mass_kg;
  }
};

/// The closed loop's vector field x' = f(x) on any scalar S (double, qc::Interval, jets,
/// Taylor series): the ARCH right-hand side verbatim, tan and 1/cos by sin and cos.
struct ArchQuadField {
  ArchQuadParams p{};
  template <class S>
  std::array<S, 12> operator()(const std::array<S, 12>& x) const {
    using std::cos;
    using std::sin;
    const S s7 = sin(x[6]), c7 = cos(x[6]), s8 = sin(x[7]), c8 = cos(x[7]), s9 = sin(x[8]),
            c9 = cos(x[8]);
    const S t8 = s8 / c8;
    const double g = p.gravity_m_s2, m = p.mass_kg();
    const double jx = p.jx(), jy = p.jy(), jz = p.jz();
    // The PD controller (height, roll, pitch; heading uncontrolled).
    const S F = S(m * g) - S(p.height_kp) * (x[2] - S(p.height_setpoint_m)) + S(p.height_kd) * x[5];
    const S tau_phi =
        -(S(p.attitude_kp) * (x[6] - S(p.roll_setpoint_rad))) - S(p.attitude_kd) * x[9];
    const S tau_theta =
        -(S(p.attitude_kp) * (x[7] - S(p.pitch_setpoint_rad))) - S(p.attitude_kd) * x[10];
    const S tau_psi(0.0);
    std::array<S, 12> d;
    d[0] = c8 * c9 * x[3] + (s7 * s8 * c9 - c7 * s9) * x[4] + (c7 * s8 * c9 + s7 * s9) * x[5];
    d[1] = c8 * s9 * x[3] + (s7 * s8 * s9 + c7 * c9) * x[4] + (c7 * s8 * s9 - s7 * c9) * x[5];
    d[2] = s8 * x[3] - s7 * c8 * x[4] - c7 * c8 * x[5];
    d[3] = x[11] * x[4] - x[10] * x[5] - S(g) * s8;
    d[4] = x[9] * x[5] - x[11] * x[3] + S(g) * c8 * s7;
    d[5] = x[10] * x[3] - x[9] * x[4] + S(g) * c8 * c7 - F / S(m);
    d[6] = x[9] + s7 * t8 * x[10] + c7 * t8 * x[11];
    d[7] = c7 * x[10] - s7 * x[11];
    d[8] = s7 / c8 * x[10] + c7 / c8 * x[11];
    d[9] = S((jy - jz) / jx) * x[10] * x[11] + tau_phi / S(jx);
    d[10] = S((jz - jx) / jy) * x[9] * x[11] + tau_theta / S(jy);
    d[11] = S((jx - jy) / jz) * x[9] * x[10] + tau_psi / S(jz);
    return d;
  }
};

/// The names of the 12 states (x1..x12) and their aliases in a specification: north, east,
/// height, u, v, w, roll, pitch, yaw, p, q, r.
inline constexpr std::array<const char*, 12> kArchQuadStateNames{
    "x1", "x2", "x3", "x4", "x5", "x6", "x7", "x8", "x9", "x10", "x11", "x12"};
inline constexpr std::array<const char*, 12> kArchQuadStateAliases{
    "north", "east", "height", "u", "v", "w", "roll", "pitch", "yaw", "p", "q", "r"};
/// Their units (for reports).
inline constexpr std::array<const char*, 12> kArchQuadStateUnits{
    "m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad", "rad/s", "rad/s", "rad/s"};
/// The index of a state named by either name; nothing for an unknown name.
std::optional<std::size_t> arch_quad_state_index(const std::string& name);

/// One requirement: above < x_i < below over the window [from_s, to_s], or at the instant
/// at_s (a step's end). Infinite bounds are absent.
struct ReachRequirement {
  std::string name;
  std::size_t output = 2;  ///< the state's index (x1 = 0)
  double above = -std::numeric_limits<double>::infinity();
  double below = std::numeric_limits<double>::infinity();
  double from_s = 0.0;
  double to_s = std::numeric_limits<double>::infinity();  ///< clipped to the horizon
  std::optional<double> at_s;                             ///< instead of the window
  /// "x3 < 1.4 m on [0, 5] s", "x3 in (0.98, 1.02) m at 5 s".
  std::string text() const;
};

/// The benchmark's specification: x3 < 1.4 on [0, 5]; x3 > 0.9 on [1, 5]; 0.98 < x3(5) < 1.02.
std::vector<ReachRequirement> arch_quad_specification();

/// One requirement of the specification, decided.
struct RequirementVerdict {
  std::string name;  ///< "height-below-1.4", "height-above-0.9-after-1s", "height-at-5s"
  std::string text;  ///< the requirement in words (ReachRequirement::text)
  Verdict verdict = Verdict::kUndecided;
  /// Certified: the smallest slack of the enclosures (> 0) [the output's unit]. Falsified: the
  /// witness's violation (< 0). Undecided: the enclosures' slack (<= 0).
  double margin = 0.0;
  /// The worst slack over the simulations (the other side of the gap).
  double simulated_margin = 0.0;
  std::array<double, 12> witness_x0{};  ///< falsified: the initial state
  double witness_time_s = 0.0;          ///< falsified: when it violates
  /// Falsified: the validated flowpipe from the witness's initial state (a point) proves the
  /// violation: some step's enclosure lies wholly beyond the limit (the trajectory, not only
  /// its simulation, violates it).
  bool witness_validated = false;
  double witness_validated_time_s = 0.0;  ///< the first such step's end
};

/// What reach_arch_quad does.
struct ArchQuadReachOptions {
  double delta = 0.4;  ///< Δ: x1..x6 ∈ [-Δ, Δ]
  ArchQuadParams params{};
  FlowpipeOptions flowpipe{};  ///< step 0.01 s, horizon 5 s by default
  /// What is decided (default the benchmark's; a --spec file replaces it).
  std::vector<ReachRequirement> requirements = arch_quad_specification();
  int max_pieces = 4096;            ///< most pieces of the initial box (splitting stops there)
  int max_depth = 18;               ///< most bisections of one piece
  int simulations = 1000;           ///< random simulations from the box (besides its 64 corners)
  double simulation_step_s = 1e-3;  ///< RK4 step of the simulations [s]
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: every core
  /// Throws InvalidInput naming the key and the allowed range.
  void validate() const;
};

/// One piece of the initial box and its flowpipe's slack per requirement.
struct ArchQuadPiece {
  std::array<Interval, 6> box{};  ///< x1..x6
  int depth = 0;
  bool complete = false;
  std::string stopped_because;
  std::vector<double> margins;  ///< per requirement (specification order)
};

/// The verdicts, the pieces and the flowpipe's height band (the hull over the pieces).
struct ArchQuadReachResult {
  Verdict verdict = Verdict::kUndecided;  ///< certified iff every requirement is
  std::vector<RequirementVerdict> requirements;
  std::vector<ArchQuadPiece> pieces;  ///< the leaves (certified or not)
  int pieces_split = 0;               ///< pieces that were split
  std::string undecided_because;      ///< when some requirement is undecided
  // Per step [t0_s[k], t1_s[k]]: the enclosure of every state over the step (hull over the
  // leaves; the whole line past a leaf's stop), and the simulations' range over it.
  std::vector<double> t0_s, t1_s;
  std::vector<std::array<Interval, 12>> states_over_step;
  std::vector<std::array<double, 12>> sim_lo, sim_hi;
  std::array<Interval, 12> final_states{};  ///< enclosure at the horizon (whole line if unknown)
  std::array<double, 12> sim_final_lo{}, sim_final_hi{};
  long flowpipe_steps = 0;
  long simulations_run = 0;  ///< the corners, the centre and the random points
  double wall_time_s = 0.0;
};

/// Decides the specification for Δ (file comment). Stops at the next piece on an interrupt
/// (undecided, "interrupted").
ArchQuadReachResult reach_arch_quad(const ArchQuadReachOptions& options);

/// The benchmark's Δ values, in order.
inline constexpr std::array<double, 3> kArchQuadDeltas{0.1, 0.4, 0.8};

}  // namespace qc
