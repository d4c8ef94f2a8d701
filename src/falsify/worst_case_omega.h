// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The worst-case ω of `lyapunov-check --worst-case`: for each attitude axis, two searches of
/// falsify (search.h) over the ideal inner loop's own disturbance class, one maximising M1 of
/// (23) and one maximising |ζ|/ζ0* (objective zeta-peak: above 1 a sample lies outside ζ0*,
/// so that the V3' entry is no longer vacuous). The class is lyapunov-check's ω box:
/// omega_components sinusoids, |A_j| <= the upper end of `inner.omega_amplitude`, F_j in
/// `inner.omega_frequency`, phases free; the rate reference is the box's largest v'
/// (v = A_v sin(2π F_v t) with A_v, F_v the upper ends of `inner.v_amplitude`,
/// `inner.v_frequency`), the plant gain b0 (Theorem 2's exact b0), from rest with f(0) = 0.
/// Each best member becomes an qc::InnerLoopRun that reproduces the search's evaluation
/// exactly (the same equations, the same closed forms of the sinusoids).

#include <vector>

#include "quadcert/falsify/search.h"
#include "quadcert/lyapunov/lyapunov_options.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

/// The falsify problem of one axis and objective (kM1 or kZetaPeak). Throws InvalidInput for
/// bad options.
FalsifyProblem worst_case_omega_problem(const ClosedLoopSetup& scenario,
                                        const LyapunovCheckOptions& o, int axis,
                                        FalsifyObjective objective);

/// The inner-loop trajectory of member `p` of `problem`'s sinusoids class (index
/// `trajectory`): run_inner_loop of it gives the statistics evaluate(problem, p) is made of.
InnerLoopRun worst_case_inner_run(const FalsifyProblem& problem, const std::vector<double>& p,
                                  long trajectory);

/// Runs the searches (axes roll, pitch, yaw; objectives m1, zeta-peak) with
/// o.worst_case.method and budget and seed o.seed, and sets o.worst_case_runs (trajectory
/// indices from 6·samples + closed_loop_samples on). NLopt's global RNG makes the searches
/// run one after another; random evaluates its samples on o.threads threads. Throws
/// InvalidInput for an unknown or inapplicable method; a search that produced no value is
/// left out (its status is in the returned results).
std::vector<MethodResult> find_worst_case_omegas(const ClosedLoopSetup& scenario,
                                                 LyapunovCheckOptions& o);

}  // namespace qc
