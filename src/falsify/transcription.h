// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Direct transcription (multiple shooting on the RK4 grid) of the error-system worst case
/// for Ipopt: the disturbance is the control, piecewise constant on the class's N pieces, with
/// its bound |d_j| <= D as variable bounds; the states x_k = (x̃1, x̃2) at every RK4 node are
/// variables tied by the defects x_{k+1} - Φ(x_k, d_j(k)) = 0, Φ the RK4 step of
/// falsify/error_system.h (the same step evaluate() takes). The objective maximises x̃1 at
/// the horizon (by the odd symmetry of (7)-(9) from rest the sign is immaterial; the peak of
/// the monotone worst case is at the horizon, proofs/worst_case.md). First derivatives are
/// exact: the Jacobian of Φ by forward AD (Eigen's AutoDiffScalar with a fixed 3-vector over
/// (x̃1, x̃2, d)) through the one templated equation; the Hessian is limited-memory.

#include <array>
#include <string>
#include <vector>

#include "falsify/problem.h"

namespace qc {

/// Φ(x, d) and its Jacobian ∂Φ/∂(x̃1, x̃2, d), rows Φ1, Φ2.
struct StepJacobian {
  std::array<double, 2> next;
  std::array<std::array<double, 3>, 2> jacobian;
};
/// One RK4 step of (7)-(9) with constant d over [t, t + h], differentiated by forward AD.
StepJacobian error_system_step_jacobian(const PositionAxisGains& g, const std::array<double, 2>& x,
                                        double d, double t_s, double h_s);

struct TranscriptionOptions {
  int max_iterations = 200;
  double tolerance = 1e-9;  ///< Ipopt's tol
  int print_level = 0;      ///< Ipopt's print_level (0: silent)
  /// Ipopt's limited_memory_init_val (with limited_memory_initialization = constant). The
  /// objective is linear and the defects nearly so: the Lagrangian's curvature is small, and
  /// Ipopt's default scaled initial curvature caps the steps (measured on the 8-piece, 40 s x
  /// problem: the default does not converge in 200 iterations, 1e-4 converges in 38, 1e-5 in
  /// 13).
  double lbfgs_initial_curvature = 1e-5;
};

struct TranscriptionResult {
  std::string status;   ///< Ipopt's ApplicationReturnStatus by name ("Solve_Succeeded", ...)
  bool solved = false;  ///< Solve_Succeeded or Solved_To_Acceptable_Level
  std::string error;    ///< an exception caught from Ipopt or the callbacks
  long iterations = 0;
  long function_evaluations = 0;   ///< evaluations of the defects (each one simulation)
  std::vector<double> controls;    ///< d_j of the final iterate, clamped to [-D, D]
  double transcribed_value = 0.0;  ///< x̃1 at the horizon in the transcription
};

/// Solves the transcription of `problem` (error-system, peak-position-error,
/// piecewise-constant; the horizon a whole number of steps per piece). Throws InvalidInput if
/// the problem is not of that form; an Ipopt failure is reported in the result.
TranscriptionResult transcribe_peak_position_error(const FalsifyProblem& problem,
                                                   const TranscriptionOptions& options = {});

}  // namespace qc
