// SPDX-License-Identifier: MIT
#include "falsify/transcription.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <exception>

#include "core/autodiff.h"
#include "core/error.h"
#include "falsify/error_system.h"

namespace qc {

namespace {

using Ipopt::Index;
using Ipopt::Number;

/// Forward AD over the three inputs of one step (x̃1, x̃2, d): a fixed-size derivative, no
/// allocation per operation.
using StepAd = Eigen::AutoDiffScalar<Eigen::Vector3d>;

/// Ipopt's "no bound" (its nlp_lower/upper_bound_inf default is ±1e19).
constexpr Number kNoBound = 1e19;
/// The starting guess of every control, as a share of D (an interior point of the box with a
/// definite sign, so that the first iterates push x̃1 up).
constexpr double kStartShare = 0.5;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

/// The transcription as an Ipopt TNLP: multiple shooting with one shooting interval per piece
/// of the control. Variables: the states x_0..x_N at the piece boundaries (2 each), then
/// d_0..d_{N-1}; constraints: x_{j+1} - Φ_j(x_j, d_j) = 0, Φ_j the piece's `steps_per_piece`
/// RK4 steps.
class ErrorSystemTnlp : public Ipopt::TNLP {
 public:
  ErrorSystemTnlp(const FalsifyProblem& pr, TranscriptionResult* out)
      : g_(pr.error.gains),
        h_(pr.error.step_s),
        k_(std::lround(pr.error.horizon_s / pr.error.step_s)),
        n_pieces_(pr.disturbance.pieces),
        bound_(pr.disturbance.bound),
        x0_{pr.error.e1_0, pr.error.e2_0},
        out_(out) {
    steps_per_piece_ = k_ / n_pieces_;
  }

  /// Φ_j over piece j from x with control d, and its Jacobian by forward AD.
  StepJacobian piece_map(long j, const std::array<double, 2>& x, double d) const {
    const std::array<StepAd, 2> xa0{StepAd(x[0], 3, 0), StepAd(x[1], 3, 1)};
    const StepAd da(d, 3, 2);
    std::array<StepAd, 2> xa = xa0;
    for (long s = 0; s < steps_per_piece_; ++s) {
      const double t = double(j * steps_per_piece_ + s) * h_;
      xa = error_system_rk4_step<StepAd>(g_, xa, t, h_, [&da](double) { return da; });
    }
    StepJacobian r;
    for (std::size_t i = 0; i < 2; ++i) {
      r.next[i] = xa[i].value();
      for (std::size_t q = 0; q < 3; ++q) r.jacobian[i][q] = xa[i].derivatives()[Eigen::Index(q)];
    }
    return r;
  }

  /// Φ_j in double (the constraint values).
  std::array<double, 2> piece_value(long j, std::array<double, 2> x, double d) const {
    for (long s = 0; s < steps_per_piece_; ++s) {
      const double t = double(j * steps_per_piece_ + s) * h_;
      x = error_system_rk4_step<double>(g_, x, t, h_, [d](double) { return d; });
    }
    return x;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = Index(2 * (n_pieces_ + 1) + n_pieces_);
    m = Index(2 * n_pieces_);
    nnz_jac_g = Index(8 * n_pieces_);  // per piece: I on x_{j+1} (2), -∂Φ/∂x_j (4), -∂Φ/∂d (2)
    nnz_h_lag = 0;                     // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kNoBound;
      x_u[i] = kNoBound;
    }
    x_l[0] = x_u[0] = x0_[0];  // the initial state is fixed
    x_l[1] = x_u[1] = x0_[1];
    for (long j = 0; j < n_pieces_; ++j) {
      x_l[control_index(j)] = -bound_;
      x_u[control_index(j)] = bound_;
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = 0.0;
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    // Controls at kStartShare·D, states simulated from them (a feasible start).
    std::array<double, 2> s = x0_;
    for (long j = 0; j < n_pieces_; ++j) x[control_index(j)] = kStartShare * bound_;
    for (long j = 0; j <= n_pieces_; ++j) {
      x[2 * j] = s[0];
      x[2 * j + 1] = s[1];
      if (j == n_pieces_) break;
      s = piece_value(j, s, kStartShare * bound_);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = -x[2 * n_pieces_];  // maximise x̃1(horizon)
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    grad[2 * n_pieces_] = -1.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    ++out_->function_evaluations;
    for (long j = 0; j < n_pieces_; ++j) {
      const auto next = piece_value(j, {x[2 * j], x[2 * j + 1]}, x[control_index(j)]);
      g[2 * j] = x[2 * (j + 1)] - next[0];
      g[2 * j + 1] = x[2 * (j + 1) + 1] - next[1];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      for (long j = 0; j < n_pieces_; ++j) {
        const Index cj = control_index(j);
        for (Index r = 0; r < 2; ++r) {
          const Index row = Index(2 * j) + r;
          rows[e] = row, cols[e++] = Index(2 * (j + 1)) + r;
          rows[e] = row, cols[e++] = Index(2 * j);
          rows[e] = row, cols[e++] = Index(2 * j + 1);
          rows[e] = row, cols[e++] = cj;
        }
      }
      return true;
    }
    Index e = 0;
    for (long j = 0; j < n_pieces_; ++j) {
      const StepJacobian sj = piece_map(j, {x[2 * j], x[2 * j + 1]}, x[control_index(j)]);
      for (int r = 0; r < 2; ++r) {
        values[e++] = 1.0;
        values[e++] = -sj.jacobian[std::size_t(r)][0];
        values[e++] = -sj.jacobian[std::size_t(r)][1];
        values[e++] = -sj.jacobian[std::size_t(r)][2];
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_->controls.resize(std::size_t(n_pieces_));
    for (long j = 0; j < n_pieces_; ++j)
      out_->controls[std::size_t(j)] = std::clamp(x[control_index(j)], -bound_, bound_);
    out_->transcribed_value = -obj;
  }

 private:
  Index control_index(long j) const { return Index(2 * (n_pieces_ + 1) + j); }
  PositionAxisGains g_;
  double h_;
  long k_;
  long n_pieces_;
  long steps_per_piece_ = 1;
  double bound_;
  std::array<double, 2> x0_;
  TranscriptionResult* out_;
};

}  // namespace

StepJacobian error_system_step_jacobian(const PositionAxisGains& g, const std::array<double, 2>& x,
                                        double d, double t_s, double h_s) {
  const std::array<StepAd, 2> xa{StepAd(x[0], 3, 0), StepAd(x[1], 3, 1)};
  const StepAd da(d, 3, 2);
  const auto next = error_system_rk4_step<StepAd>(g, xa, t_s, h_s, [&da](double) { return da; });
  StepJacobian r;
  for (std::size_t i = 0; i < 2; ++i) {
    r.next[i] = next[i].value();
    for (std::size_t j = 0; j < 3; ++j) r.jacobian[i][j] = next[i].derivatives()[Eigen::Index(j)];
  }
  return r;
}

TranscriptionResult transcribe_peak_position_error(const FalsifyProblem& pr,
                                                   const TranscriptionOptions& o) {
  if (pr.system != FalsifySystem::kErrorSystem ||
      pr.objective != FalsifyObjective::kPeakPositionError ||
      pr.disturbance.kind != DisturbanceClassKind::kPiecewiseConstant) {
    throw InvalidInput(
        "method = ipopt: applies to system error-system, objective peak-position-error, class "
        "piecewise-constant only");
  }
  const long k = std::lround(pr.error.horizon_s / pr.error.step_s);
  require(k % pr.disturbance.pieces == 0, "pieces", pr.disturbance.pieces,
          "a divisor of the number of RK4 steps " + std::to_string(k) + " (for ipopt)");
  TranscriptionResult out;
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", o.print_level);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("max_iter", o.max_iterations);
    app->Options()->SetNumericValue("tol", o.tolerance);
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    app->Options()->SetStringValue("limited_memory_initialization", "constant");
    app->Options()->SetNumericValue("limited_memory_init_val", o.lbfgs_initial_curvature);
    Ipopt::ApplicationReturnStatus st = app->Initialize();
    if (st != Ipopt::Solve_Succeeded) {
      out.status = status_name(st);
      out.error = "Ipopt initialisation failed";
      return out;
    }
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new ErrorSystemTnlp(pr, &out);
    st = app->OptimizeTNLP(nlp);
    out.status = status_name(st);
    out.solved = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  } catch (const std::exception& e) {
    out.error = e.what();
    if (out.status.empty()) out.status = "exception";
  }
  return out;
}

}  // namespace qc
