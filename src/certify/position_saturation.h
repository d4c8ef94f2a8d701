// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The `position-saturation` condition of `quadcert gain-region`: what the arctan saturation of
/// the position laws (9), (10) and the z law (control/position_law.h) guarantees for EVERY state,
/// over a box of the position gains m_i, n_i:
///  - thrust_margin = inf over states of (τ3 + g) > 0: the vertical demand is bounded away from
///    zero, so (11)-(12) are defined and the vehicle is fully actuated (the paper's remark after
///    (12) that φ^d = θ^d = π/2 "could be circumvented");
///  - tilt_margin = cos(sup over states of the commanded tilt) - cos(limit) > 0: the largest tilt
///    acos(cos φ^d cos θ^d) that (11)-(12) can command stays below
///    `position_saturation.max_tilt_deg`.
/// The states are every position and velocity error (x̃1, x̃2 of each axis, unbounded) and
/// every reference acceleration with |ẍ^d|, |ÿ^d| <= position_saturation.reference_accel_xy_m_s2
/// and |z̈^d| <= position_saturation.reference_accel_z_m_s2, any target yaw ψ^d.
///
/// Derivation (proofs/position_saturation.md). Each law is τ = -m·atan(s) - n·atan(w) + a with
/// s, w independent over the states (s = k x̃1 + l x̃2, w = l x̃2, x̃1 free), so τ ranges over
/// the open interval (a - S, a + S), S = (m + n)π/2, approached at atan(s) = atan(w) = ∓π/2:
/// the saturation extremes, evaluated here by calling position_law_from_atans with
/// atan(∓∞) (interval atan encloses ±π/2). The three axes have independent states, so
/// (τ1, τ2, τ3) ranges over the product of the three intervals.
///  - inf (τ3 + g) is the z law at atan = +π/2 and a = -A_z.
///  - For the exact (12), (1)-(3) give cos φ^d cos θ^d = (τ3 + g)/u1 = v/sqrt(H² + v²) with
///    v = τ3 + g and H² = τ1² + τ2² (independent of ψ^d). For v > 0 this decreases in H and
///    increases in v, so the largest tilt is approached at the corner |τ1| = S1 + A_xy,
///    |τ2| = S2 + A_xy, v = inf v. The condition evaluates qc::target_attitude (the project's
///    (11)-(12), exact form, ψ^d = 0) at that corner and takes cos φ^d·cos θ^d. If v can be
///    <= 0 the corner value is <= 0 <= cos(limit) (limit <= 90°) and the true tilt reaches
///    at least 90°, so the tilt margin fails, as it must.
/// Gains in a box: S and v are monotone in m, n, so the corner over a gain box is enclosed by the
/// same evaluation on the gain intervals. The sup is not attained (the saturation is open): the
/// claims are "bounded away" (a margin of 0 counts as failing), the natural reading for a design.

#include <memory>

#include "quadcert/certify/condition.h"

namespace qc {

/// Key of the tilt limit [deg], in (0, 90].
inline constexpr const char* kPositionSaturationMaxTiltKey = "position_saturation.max_tilt_deg";
/// Key of the bound on |ẍ^d| and |ÿ^d| [m/s²], >= 0.
inline constexpr const char* kPositionSaturationAccelXyKey =
    "position_saturation.reference_accel_xy_m_s2";
/// Key of the bound on |z̈^d| [m/s²], >= 0.
inline constexpr const char* kPositionSaturationAccelZKey =
    "position_saturation.reference_accel_z_m_s2";

/// The position-saturation condition (file comment). Reads position.{x,y,z}.{m,n},
/// vehicle.gravity_m_s2 (a fixed value) and the three keys above.
std::unique_ptr<Condition> make_position_saturation_condition();

/// Defaults of the condition's own keys: tilt limit 90° (the under-actuated tilt the paper
/// says (11)-(12) avoid), |ẍ^d|, |ÿ^d| <= 0.2 m/s² (the §5.1 circle: a·ω² = 5 m·(0.2 rad/s)²),
/// |z̈^d| <= 0 (z^d is constant in §5.1 and §5.2).
std::map<std::string, double> position_saturation_defaults();

}  // namespace qc
