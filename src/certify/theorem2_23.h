// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The condition `theorem2-23` of `quadcert gain-region`: condition (23) of Theorem 2,
/// α1·fal(ζ0, σ1, δ2) >= M1, on one attitude axis (the one templated margin,
/// loops/inner_loop_lyapunov.h: condition23_margin). It reads the scenario keys
/// attitude.<axis>.{alpha1, sigma1, delta2} and its own keys M1 and ζ0 (below), which the
/// paper does not state: a certificate relative to a given M1 is not a certificate of the loop.

#include <map>
#include <memory>
#include <string>

#include "quadcert/certify/condition.h"

namespace qc {

/// Keys of the bound M1 on |v' + β1·e1| [rad/s²] and of ζ0 [rad/s].
inline constexpr const char* kTheorem223M1Key = "theorem2_23.m1";
inline constexpr const char* kTheorem223Zeta0Key = "theorem2_23.zeta0_rad_s";

/// theorem2-23 on one attitude axis (already checked: roll, pitch or yaw).
std::unique_ptr<Condition> make_theorem2_23_condition(const std::string& axis);

/// Defaults of the condition's own keys: an illustrative M1 = 10 rad/s² and ζ0 = 0.1 rad/s
/// (the paper states neither), for which (23) asks α1 >= 10/sqrt(0.1) ≈ 31.6 (σ1 = 0.5,
/// δ2 = 0.01).
std::map<std::string, double> theorem2_23_defaults();

}  // namespace qc
