// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Direct transcription (multiple shooting over the class's pieces; single shooting for the
/// sinusoids class, whose parameters A_j, F_j, φ_j are the variables with the class's box as
/// bounds) of a worst-case problem for Ipopt. The disturbance is the control: per piece one value
/// d_j (piecewise-constant) or the node values d_0..d_N of a continuous piecewise-linear d
/// (piecewise-linear), with the class's bounds as constraints (|d_j| <= D as variable bounds,
/// |d_{j+1} - d_j| <= R·Δ as linear constraints). The states at the piece boundaries are variables
/// tied by the defects x_{j+1} - Φ_j(x_j, controls of piece j) = 0, where Φ_j runs the piece with
/// the project's own templated equations on an AD scalar:
///  - error-system: the RK4 step of loops/error_system.h over (7)-(9) with d additive
///    (state x̃1, x̃2);
///  - inner-loop: the real qc::AdrcAxisControllerOf (ESO (16)-(17) forward Euler, NLSEF (20))
///    at T on the plant (14) with f' = d, (14) stepped exactly by
///    qc::inner_loop_plant_zoh_step with the exact piece integrals of
///    qc::linear_piece_integrals (state x1, z1, z2, f).
/// The objective is ±(the objective's quantity at one sample): x̃1 at the horizon
/// (peak-position-error), e1 or e2 (peak-eso-error), v' + β1·e1 (m1) or ζ (zeta-peak) at the
/// last analysed sample (m1 with a moving reference: the last analysed sample where |v'| is
/// largest); both signs are solved and the better one kept.
/// The peak of a max-over-time objective is thereby placed at the end, which the free
/// controls allow. First derivatives are exact (forward AD, qc::AutoDiffN, through the one
/// templated equation); the Hessian is limited-memory. The transcribed solution is only a
/// candidate: falsify/search.cc re-simulates it with evaluate() and reports that value.

#include <array>
#include <string>
#include <vector>

#include "quadcert/falsify/problem.h"

namespace qc {

/// Φ(x, d) and its Jacobian ∂Φ/∂(x̃1, x̃2, d), rows Φ1, Φ2.
struct StepJacobian {
  std::array<double, 2> next;
  std::array<std::array<double, 3>, 2> jacobian;
};
/// One RK4 step of (7)-(9) with constant d over [t, t + h], differentiated by forward AD.
StepJacobian error_system_step_jacobian(const PositionAxisGains& g, const std::array<double, 2>& x,
                                        double d, double t_s, double h_s);

/// Why Ipopt cannot transcribe `problem` ("" when it can): the system/objective/class
/// combination, or pieces that do not lie on the integration grid. Names the combination.
std::string ipopt_unsupported_reason(const FalsifyProblem& problem);

/// Number of states of the transcription of `problem` (2 error-system, 4 inner-loop) and of
/// controls per piece (1 piecewise-constant, 2 piecewise-linear: the piece's two nodes).
int transcription_state_count(const FalsifyProblem& problem);
int transcription_piece_control_count(const FalsifyProblem& problem);
/// The state at the start (x̃1(0), x̃2(0)) or (x1 = 0, z1 = 0, z2 = 0, f0).
std::vector<double> transcription_initial_state(const FalsifyProblem& problem);

/// Φ_j: piece `piece` run from `state` with `controls` (length
/// transcription_piece_control_count), in double.
std::vector<double> transcription_piece_value(const FalsifyProblem& problem, long piece,
                                              const std::vector<double>& state,
                                              const std::vector<double>& controls);
/// Φ_j and its Jacobian by forward AD: jacobian[i][q], q over the states then the controls.
struct PieceJacobian {
  std::vector<double> next;
  std::vector<std::vector<double>> jacobian;
};
PieceJacobian transcription_piece_jacobian(const FalsifyProblem& problem, long piece,
                                           const std::vector<double>& state,
                                           const std::vector<double>& controls);

/// Sinusoids class (single shooting): the objective's end quantity at class parameters `p`
/// (A_j, F_j, φ_j) simulated over the whole horizon, and its gradient by forward AD.
double transcription_sinusoid_end_quantity(const FalsifyProblem& problem,
                                           const std::vector<double>& p);
std::vector<double> transcription_sinusoid_gradient(const FalsifyProblem& problem,
                                                    const std::vector<double>& p);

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
  std::string status;   ///< Ipopt's ApplicationReturnStatus by name, per sign ("+: ...; -: ...")
  bool solved = false;  ///< Solve_Succeeded or Solved_To_Acceptable_Level for the kept sign
  std::string error;    ///< an exception caught from Ipopt or the callbacks
  long iterations = 0;  ///< summed over both signs
  long function_evaluations = 0;   ///< evaluations of the defects (each one simulation)
  double sign = 1.0;               ///< the sign kept (+1: maximise the quantity, -1: minimise)
  std::vector<double> controls;    ///< the controls of the kept sign, clamped to [-D, D]
  std::vector<double> parameters;  ///< the class's parameter vector of those controls
  double transcribed_value = 0.0;  ///< sign·quantity at the end in the transcription
};

/// Solves the transcription of `problem` for both signs (one if odd in d) and keeps the one whose
/// parameters re-simulate (evaluate()) to the larger objective. Throws InvalidInput if
/// ipopt_unsupported_reason(problem) is not empty; an Ipopt failure is reported in the result
/// (empty parameters when neither sign produced an iterate).
TranscriptionResult transcribe_worst_case(const FalsifyProblem& problem,
                                          const TranscriptionOptions& options = {});

}  // namespace qc
