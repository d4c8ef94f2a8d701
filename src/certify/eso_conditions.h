// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The ESO conditions of `quadcert gain-region` (certify/condition.h says how a box is
/// decided), each evaluating the project's templated ESO equations (control/eso.h):
///  - eso-condition: β2 - ¾·β1² > 0 per attitude axis, the sufficient condition the paper
///    quotes from [30] after (19) (a condition on the gains, stated here once as the claim);
///  - eso-linear-discrete: the forward-Euler ESO error map at period T in fal's linear region
///    is Schur stable (Jury conditions), per attitude axis;
///  - eso-discrete-roa: a certified region of attraction of the nonlinear discrete error map
///    (ω = 0) of one axis, a sublevel set of the quadratic Lyapunov function of its linear part;
///    falsified where the linear part has an eigenvalue of modulus > 1 (a Jury margin < 0 in
///    Interval and MPFI): the map equals it near 0, so e = 0 is not stable (eso_conditions.cc).
/// They read the scenario keys attitude.<axis>.{beta1, beta2, eso_alpha, delta1} and
/// scenario.sample_period_s (certify/condition_inputs.h); eso-discrete-roa also its own keys
/// below, the errors that are its box dimensions.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadcert/certify/condition.h"

namespace qc {

/// Keys of eso-discrete-roa's box dimensions: the errors e1 [rad/s] and e2 [rad/s²].
inline constexpr const char* kEsoDiscreteRoaE1Key = "eso_discrete_roa.e1_rad_s";
inline constexpr const char* kEsoDiscreteRoaE2Key = "eso_discrete_roa.e2_rad_s2";

/// eso-condition on every axis of `axes` (already checked: roll, pitch, yaw).
std::unique_ptr<Condition> make_eso_condition_condition(const std::vector<std::string>& axes);
/// eso-linear-discrete on every axis of `axes`.
std::unique_ptr<Condition> make_eso_linear_discrete_condition(const std::vector<std::string>& axes);
/// eso-discrete-roa on one axis.
std::unique_ptr<Condition> make_eso_discrete_roa_condition(const std::string& axis);

/// Defaults of eso-discrete-roa's own keys (the origin e = 0; they are box dimensions).
std::map<std::string, double> eso_discrete_roa_defaults();

}  // namespace qc
