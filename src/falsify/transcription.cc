// SPDX-License-Identifier: MIT
#include "quadcert/falsify/transcription.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "quadcert/control/error_systems.h"
#include "quadcert/core/autodiff.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/scalar.h"
#include "quadcert/loops/error_system.h"
#include "quadcert/loops/inner_loop.h"
#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/lyapunov/sinusoid.h"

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

/// AD scalar of a piece map: at most 4 states and 2 controls (fixed size, no allocation).
constexpr int kAdSize = 6;
using PieceAd = AutoDiffN<kAdSize>;

constexpr double kTwoPi = 2.0 * kPi;

bool is_piecewise_linear(const FalsifyProblem& pr) {
  return pr.disturbance.kind == DisturbanceClassKind::kPiecewiseLinear;
}

/// The integration grid: sample period (RK4 step or T), samples and samples per piece.
struct Grid {
  double dt = 0.0;
  long steps = 0;
  long per_piece = 0;
  double piece_s = 0.0;
};

Grid grid_of(const FalsifyProblem& pr) {
  Grid g;
  const bool error = pr.system == FalsifySystem::kErrorSystem;
  g.dt = error ? pr.error.step_s : pr.inner.sample_period_s;
  const double horizon = error ? pr.error.horizon_s : pr.inner.horizon_s;
  g.steps = std::lround(horizon / g.dt);
  g.per_piece = g.steps / pr.disturbance.pieces;
  g.piece_s = horizon / double(pr.disturbance.pieces);
  return g;
}

/// Runs `count` samples of piece `piece` from x (the piece's first sample onwards) with the
/// piece's disturbance d(τ) = c0 + (c1 - c0)·τ/Δ, τ from the piece's start (c1 = c0 for a
/// constant piece). The one templated equation of each system, on scalar S.
template <class S>
std::array<S, 4> advance_piece(const FalsifyProblem& pr, const Grid& g, long piece, long count,
                               std::array<S, 4> x, const S& c0, const S& c1) {
  const S slope = S((c1 - c0) / g.piece_s);
  const double t_piece = double(piece) * g.piece_s;
  const long k0 = piece * g.per_piece;
  if (pr.system == FalsifySystem::kErrorSystem) {
    std::array<S, 2> e{x[0], x[1]};
    for (long s = 0; s < count; ++s) {
      const double t = double(k0 + s) * g.dt;
      e = error_system_rk4_step<S>(pr.error.gains, e, t, g.dt, [&](double ts) {
        return S(c0 + slope * (ts - t_piece));  // (7)-(9) with this piece's d
      });
    }
    return {e[0], e[1], x[2], x[3]};
  }
  const double T = g.dt;
  InnerLoopStepperOf<S> loop(inner_loop_options(pr.inner));
  loop.reset({x[0], x[1], x[2]});
  S f = x[3];
  for (long s = 0; s < count; ++s) {
    const long k = k0 + s;
    const double t = double(k) * T;
    // f' = ω linear on the period: ω(t) = c0 + slope·(t - t_piece); exact integrals.
    const S w_start = S(c0 + slope * (t - t_piece));
    const std::array<S, 2> integrals = linear_piece_integrals<S>(w_start, slope, T);
    loop.step(k, {f, S(f * T + integrals[1])});  // (20), (16)-(17), then the plant (14)
    f = S(f + integrals[0]);
  }
  const InnerLoopStateOf<S> end = loop.state();
  return {end.x1, end.z1, end.z2, f};
}

/// The objective's quantity at sample k of state x (see the file comment).
template <class S>
S end_quantity(const FalsifyProblem& pr, const Grid& g, long k, const std::array<S, 4>& x) {
  if (pr.system == FalsifySystem::kErrorSystem) return x[0];
  const InnerLoopSetup& in = pr.inner;
  const InnerLoopOptions o = inner_loop_options(in);
  InnerLoopSampleOf<S> at;  // the sample's state (no command is needed)
  at.t_s = double(k) * g.dt;
  at.v = o.reference.v(at.t_s);
  at.v_dot = o.reference.v_dot(at.t_s);
  at.x1 = x[0];
  at.z1 = x[1];
  at.z2 = x[2];
  at.f = x[3];
  const std::array<S, 2> e = inner_loop_eso_errors(at);
  switch (pr.objective) {
    case FalsifyObjective::kPeakEsoError:
      return in.eso_error_component == 1 ? e[0] : e[1];
    case FalsifyObjective::kM1:
      return S(inner_loop_drive(in.params.eso, S(at.v_dot), e[0]));
    default:  // zeta-peak
      return inner_loop_zeta(at);
  }
}

/// The sample whose quantity is the transcription's objective: the error system's last
/// sample (the horizon); for the inner loop the last counted one (its analysis skips the last
/// row, which has no central difference), except for m1 with a moving reference, where it is
/// the last counted sample at which |v'| is largest (M1 = max |v' + β1·e1| peaks there).
long objective_sample(const FalsifyProblem& pr, const Grid& g) {
  if (pr.system == FalsifySystem::kErrorSystem) return g.steps;
  const long last = g.steps - 1;
  const InnerLoopSetup& in = pr.inner;
  if (pr.objective != FalsifyObjective::kM1 || in.v_amplitude == 0.0) return last;
  const double wv = kTwoPi * in.v_frequency_hz;
  long best = last;
  double best_v = -1.0;
  for (long k = last; k >= 1; --k) {
    const double t = double(k) * g.dt;
    if (t + 0.5 * g.dt < in.settle_s) break;
    const double v_dot = std::abs(in.v_amplitude * wv * std::cos(wv * t));
    if (v_dot > best_v) best_v = v_dot, best = k;
  }
  return best;
}

/// The piece whose start node the objective sample is reached from, and the samples after it.
std::pair<long, long> objective_piece(const FalsifyProblem& pr, const Grid& g) {
  const long k = objective_sample(pr, g);
  const long j = std::min(k / g.per_piece, long(pr.disturbance.pieces) - 1);
  return {j, k - j * g.per_piece};
}

/// Φ_j (count samples) in double.
std::array<double, 4> piece_value(const FalsifyProblem& pr, const Grid& g, long j, long count,
                                  const std::array<double, 4>& x, double c0, double c1) {
  return advance_piece<double>(pr, g, j, count, x, c0, c1);
}

/// AD seeds of a piece: the ns states then the nc controls.
struct AdPiece {
  std::array<PieceAd, 4> x;
  PieceAd c0, c1;
};
AdPiece seed_piece(int ns, int nc, const std::array<double, 4>& x, double c0, double c1) {
  AdPiece a;
  for (int i = 0; i < 4; ++i)
    a.x[std::size_t(i)] = i < ns ? make_variable_n<kAdSize>(x[std::size_t(i)], i) : PieceAd(0.0);
  a.c0 = make_variable_n<kAdSize>(c0, ns);
  a.c1 = nc == 2 ? make_variable_n<kAdSize>(c1, ns + 1) : a.c0;
  return a;
}

/// The transcription as an Ipopt TNLP: multiple shooting with one shooting interval per piece.
/// Variables: the states x_0..x_N at the piece boundaries (ns each), then the controls (N per
/// piece values, or N + 1 nodes); constraints: x_{j+1} - Φ_j(x_j, controls_j) = 0, then for
/// piecewise-linear -R·Δ <= d_{j+1} - d_j <= R·Δ.
class ShootingTnlp : public Ipopt::TNLP {
 public:
  ShootingTnlp(const FalsifyProblem& pr, double sign, TranscriptionResult* out)
      : pr_(pr),
        g_(grid_of(pr)),
        n_(pr.disturbance.pieces),
        ns_(transcription_state_count(pr)),
        nc_(transcription_piece_control_count(pr)),
        sign_(sign),
        out_(out) {
    const auto x0 = transcription_initial_state(pr);
    for (int i = 0; i < ns_; ++i) x0_[std::size_t(i)] = x0[std::size_t(i)];
  }

  /// Ipopt calls this after every iteration: returning false stops the solve
  /// (User_Requested_Stop) once SIGINT or SIGTERM has arrived (core/interrupt.h).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !interrupt_requested();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = Index(ns_ * (n_ + 1) + controls());
    m = Index(ns_ * n_ + rate_rows());
    nnz_jac_g = Index(n_ * ns_ * (1 + ns_ + nc_) + 2 * rate_rows());
    nnz_h_lag = 0;  // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kNoBound;
      x_u[i] = kNoBound;
    }
    for (int i = 0; i < ns_; ++i) x_l[i] = x_u[i] = x0_[std::size_t(i)];  // fixed start
    for (long q = 0; q < controls(); ++q) {
      x_l[control_index(q)] = -pr_.disturbance.bound;
      x_u[control_index(q)] = pr_.disturbance.bound;
    }
    for (Index i = 0; i < m; ++i) g_l[i] = g_u[i] = 0.0;
    const double step = pr_.disturbance.rate_bound * g_.piece_s;  // |d'| <= R on a piece
    for (long j = 0; j < rate_rows(); ++j) {
      g_l[ns_ * n_ + j] = -step;
      g_u[ns_ * n_ + j] = step;
    }
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    // Controls at sign·kStartShare·D (slope 0 for the nodes: feasible), states simulated.
    const double c = sign_ * kStartShare * pr_.disturbance.bound;
    for (long q = 0; q < controls(); ++q) x[control_index(q)] = c;
    std::array<double, 4> s = x0_;
    for (long j = 0; j <= n_; ++j) {
      for (int i = 0; i < ns_; ++i) x[state_index(j, i)] = s[std::size_t(i)];
      if (j == n_) break;
      s = piece_value(pr_, g_, j, g_.per_piece, s, c, c);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    return guarded([&] {
      const auto [j, steps] = objective_piece(pr_, g_);
      const auto end = piece_value(pr_, g_, j, steps, node(x, j), c0(x, j), c1(x, j));
      obj = -sign_ * end_quantity<double>(pr_, g_, j * g_.per_piece + steps, end);
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    return guarded([&] {
      std::fill(grad, grad + n, 0.0);
      const auto [j, steps] = objective_piece(pr_, g_);
      const AdPiece a = seed_piece(ns_, nc_, node(x, j), c0(x, j), c1(x, j));
      const auto end = advance_piece<PieceAd>(pr_, g_, j, steps, a.x, a.c0, a.c1);
      const PieceAd q = end_quantity<PieceAd>(pr_, g_, j * g_.per_piece + steps, end);
      for (int i = 0; i < ns_; ++i) grad[state_index(j, i)] = -sign_ * q.derivatives()[i];
      for (int r = 0; r < nc_; ++r)
        grad[control_index(piece_control(j, r))] += -sign_ * q.derivatives()[ns_ + r];
    });
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return guarded([&] {
      ++out_->function_evaluations;
      for (long j = 0; j < n_; ++j) {
        const auto next = piece_value(pr_, g_, j, g_.per_piece, node(x, j), c0(x, j), c1(x, j));
        for (int i = 0; i < ns_; ++i)
          g[ns_ * j + i] = x[state_index(j + 1, i)] - next[std::size_t(i)];
      }
      for (long j = 0; j < rate_rows(); ++j)
        g[ns_ * n_ + j] = x[control_index(j + 1)] - x[control_index(j)];
    });
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      for (long j = 0; j < n_; ++j) {
        for (int r = 0; r < ns_; ++r) {
          const Index row = Index(ns_ * j + r);
          rows[e] = row, cols[e++] = state_index(j + 1, r);
          for (int i = 0; i < ns_; ++i) rows[e] = row, cols[e++] = state_index(j, i);
          for (int q = 0; q < nc_; ++q)
            rows[e] = row, cols[e++] = control_index(piece_control(j, q));
        }
      }
      for (long j = 0; j < rate_rows(); ++j) {
        const Index row = Index(ns_ * n_ + j);
        rows[e] = row, cols[e++] = control_index(j + 1);
        rows[e] = row, cols[e++] = control_index(j);
      }
      return true;
    }
    return guarded([&] {
      Index e = 0;
      for (long j = 0; j < n_; ++j) {
        const AdPiece a = seed_piece(ns_, nc_, node(x, j), c0(x, j), c1(x, j));
        const auto next = advance_piece<PieceAd>(pr_, g_, j, g_.per_piece, a.x, a.c0, a.c1);
        for (int r = 0; r < ns_; ++r) {
          const auto& d = next[std::size_t(r)].derivatives();
          values[e++] = 1.0;
          for (int i = 0; i < ns_ + nc_; ++i) values[e++] = -d[i];
        }
      }
      for (long j = 0; j < rate_rows(); ++j) {
        values[e++] = 1.0;
        values[e++] = -1.0;
      }
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    const double bound = pr_.disturbance.bound;
    out_->controls.resize(std::size_t(controls()));
    for (long q = 0; q < controls(); ++q)
      out_->controls[std::size_t(q)] = std::clamp(x[control_index(q)], -bound, bound);
    out_->transcribed_value = -obj;
  }

  std::string callback_error;  ///< the first exception a callback threw

  /// D·max_j |∂objective/∂control_j| at the starting point: how much the objective can move
  /// over the controls' range, the scale Ipopt's objective is divided by.
  double start_objective_range() {
    Index n = 0, m = 0, nj = 0, nh = 0;
    IndexStyleEnum style = C_STYLE;
    get_nlp_info(n, m, nj, nh, style);
    std::vector<Number> x(static_cast<std::size_t>(n)), grad(static_cast<std::size_t>(n));
    get_starting_point(n, true, x.data(), false, nullptr, nullptr, m, false, nullptr);
    if (!eval_grad_f(n, x.data(), true, grad.data())) return 0.0;
    double g = 0.0;
    for (long q = 0; q < controls(); ++q)
      g = std::fmax(g, std::abs(grad[std::size_t(control_index(q))]));
    return g * pr_.disturbance.bound;
  }

 private:
  long controls() const { return nc_ == 2 ? n_ + 1 : n_; }
  long rate_rows() const { return nc_ == 2 ? n_ : 0; }
  Index state_index(long j, int i) const { return Index(ns_ * j + i); }
  Index control_index(long q) const { return Index(ns_ * (n_ + 1) + q); }
  long piece_control(long j, int r) const { return j + r; }
  std::array<double, 4> node(const Number* x, long j) const {
    std::array<double, 4> s{0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < ns_; ++i) s[std::size_t(i)] = x[state_index(j, i)];
    return s;
  }
  double c0(const Number* x, long j) const { return x[control_index(j)]; }
  double c1(const Number* x, long j) const { return x[control_index(nc_ == 2 ? j + 1 : j)]; }
  /// Runs a callback body; an exception becomes `false` (Ipopt then stops or backtracks) and
  /// is kept for the report.
  template <class F>
  bool guarded(F&& body) {
    try {
      body();
      return true;
    } catch (const std::exception& e) {
      if (callback_error.empty()) callback_error = e.what();
      return false;
    }
  }

  const FalsifyProblem& pr_;
  Grid g_;
  long n_;
  int ns_, nc_;
  double sign_;
  std::array<double, 4> x0_{0.0, 0.0, 0.0, 0.0};
  TranscriptionResult* out_;
};

// ---- sinusoids: single shooting ----------------------------------------------------------

/// Most sinusoids Ipopt transcribes: the gradient is a fixed-size AD vector of 3 per sinusoid
/// (constants then carry zero derivatives; Eigen's dynamic AD would drop them when a
/// zero-length constant meets an expression in a release build).
constexpr int kMaxIpoptSinusoids = 4;
using SineAd = AutoDiffN<3 * kMaxIpoptSinusoids>;

/// The objective's quantity at its objective sample when d is the sinusoid sum of `p`
/// (A_j, F_j, φ_j), simulated over the whole horizon on scalar S (single shooting).
template <class S>
S sinusoid_end_quantity(const FalsifyProblem& pr, const Grid& g, const std::vector<S>& p) {
  const auto omega = [&p](double t) {
    S w = S(0.0);
    for (std::size_t j = 0; j + 2 < p.size(); j += 3)
      w = S(w + sinusoid_value(p[j], p[j + 1], p[j + 2], t));
    return w;
  };
  if (pr.system == FalsifySystem::kErrorSystem) {
    std::array<S, 2> e{S(pr.error.e1_0), S(pr.error.e2_0)};
    for (long k = 0; k < g.steps; ++k)
      e = error_system_rk4_step<S>(pr.error.gains, e, double(k) * g.dt, g.dt, omega);
    return e[0];
  }
  const InnerLoopSetup& in = pr.inner;
  const double T = g.dt;
  const auto f_of = [&](double t) {  // f = f0 + ∫ω and ∫f, closed forms
    S f = S(in.f0), fi = S(in.f0 * t);
    for (std::size_t j = 0; j + 2 < p.size(); j += 3) {
      f = S(f + sinusoid_integral(p[j], p[j + 1], p[j + 2], t));
      fi = S(fi + sinusoid_integral2(p[j], p[j + 1], p[j + 2], t));
    }
    return std::array<S, 2>{f, fi};
  };
  InnerLoopStepperOf<S> loop(inner_loop_options(in));
  std::array<S, 2> now = f_of(0.0);
  const long last = objective_sample(pr, g);
  for (long k = 0; k < last; ++k) {
    const std::array<S, 2> next = f_of(double(k) * T + T);
    loop.step(k, {now[0], S(next[1] - now[1])});
    now = next;
  }
  const InnerLoopStateOf<S> end = loop.state();
  return end_quantity<S>(pr, g, last, {end.x1, end.z1, end.z2, now[0]});
}

/// Single shooting for the sinusoids class: the class's parameters (A_j, F_j, φ_j) are the
/// variables, with the class's box as bounds; no constraints; the gradient by forward AD
/// (qc::AutoDiff, 3K derivatives) through the whole simulation.
class SinusoidTnlp : public Ipopt::TNLP {
 public:
  SinusoidTnlp(const FalsifyProblem& pr, double sign, TranscriptionResult* out)
      : pr_(pr),
        g_(grid_of(pr)),
        lo_(pr.disturbance.lower()),
        hi_(pr.disturbance.upper()),
        sign_(sign),
        out_(out) {}

  /// Ipopt calls this after every iteration: returning false stops the solve
  /// (User_Requested_Stop) once SIGINT or SIGTERM has arrived (core/interrupt.h).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !interrupt_requested();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = Index(lo_.size());
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    for (Index i = 0; i < n; ++i) x_l[i] = lo_[std::size_t(i)], x_u[i] = hi_[std::size_t(i)];
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    // Frequencies and phases at their centres; amplitudes at sign·kStartShare·A.
    for (Index i = 0; i < n; ++i) {
      x[i] = 0.5 * (lo_[std::size_t(i)] + hi_[std::size_t(i)]);
      if (i % 3 == 0) x[i] = sign_ * kStartShare * hi_[std::size_t(i)];
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    ++out_->function_evaluations;
    obj = -sign_ * sinusoid_end_quantity<double>(pr_, g_, std::vector<double>(x, x + n));
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    std::vector<SineAd> p;
    for (Index i = 0; i < n; ++i)
      p.push_back(make_variable_n<3 * kMaxIpoptSinusoids>(x[i], int(i)));
    const SineAd q = sinusoid_end_quantity<SineAd>(pr_, g_, p);
    for (Index i = 0; i < n; ++i) grad[i] = -sign_ * q.derivatives()[i];
    return std::isfinite(q.value());
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->controls.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i)
      out_->controls[std::size_t(i)] = std::clamp(x[i], lo_[std::size_t(i)], hi_[std::size_t(i)]);
    out_->transcribed_value = -obj;
  }
  /// max_i |∂objective/∂p_i|·(hi_i - lo_i)/2 at the start (see ShootingTnlp).
  double start_objective_range() {
    Index n = Index(lo_.size());
    std::vector<Number> x(lo_.size()), grad(lo_.size());
    get_starting_point(n, true, x.data(), false, nullptr, nullptr, 0, false, nullptr);
    eval_grad_f(n, x.data(), true, grad.data());
    double r = 0.0;
    for (std::size_t i = 0; i < lo_.size(); ++i)
      r = std::fmax(r, std::abs(grad[i]) * 0.5 * (hi_[i] - lo_[i]));
    return r;
  }
  std::string callback_error;

 private:
  const FalsifyProblem& pr_;
  Grid g_;
  std::vector<double> lo_, hi_;
  double sign_;
  TranscriptionResult* out_;
};

/// The class's parameter vector of transcription controls (piecewise-linear: the first node
/// and the slopes, which the class's clamp leaves unchanged since every node is in [-D, D]).
std::vector<double> class_parameters(const FalsifyProblem& pr, const std::vector<double>& u) {
  if (!is_piecewise_linear(pr)) return u;
  const double piece_s = grid_of(pr).piece_s, r = pr.disturbance.rate_bound;
  std::vector<double> p(u.size());
  p[0] = u[0];
  for (std::size_t i = 1; i < u.size(); ++i) p[i] = std::clamp((u[i] - u[i - 1]) / piece_s, -r, r);
  return p;
}

/// One Ipopt solve with the given sign.
TranscriptionResult solve_one_sign(const FalsifyProblem& pr, const TranscriptionOptions& o,
                                   double sign) {
  TranscriptionResult out;
  out.sign = sign;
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
    const bool sines = pr.disturbance.kind == DisturbanceClassKind::kSinusoids;
    ShootingTnlp* shooting = sines ? nullptr : new ShootingTnlp(pr, sign, &out);
    SinusoidTnlp* single = sines ? new SinusoidTnlp(pr, sign, &out) : nullptr;
    Ipopt::SmartPtr<Ipopt::TNLP> nlp;
    if (sines) {
      nlp = single;
    } else {
      nlp = shooting;
    }
    // The objective's own scale varies by orders (x̃1 in m, e1 ~ W/β2' ~ 1e-3 rad/s): divided
    // by its range over the controls at the start, a full move of the controls changes it by
    // O(1), which is what the constant limited-memory curvature assumes.
    const double range =
        sines ? single->start_objective_range() : shooting->start_objective_range();
    if (range > 0.0 && std::isfinite(range))
      app->Options()->SetNumericValue("obj_scaling_factor", 1.0 / range);
    st = app->OptimizeTNLP(nlp);
    out.status = status_name(st);
    out.solved = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    out.error = sines ? single->callback_error : shooting->callback_error;
    if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  } catch (const std::exception& e) {
    out.error = e.what();
    if (out.status.empty()) out.status = "exception";
  }
  throw_if_interrupted();  // a stopped solve is no result
  if (!out.controls.empty()) out.parameters = class_parameters(pr, out.controls);
  return out;
}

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

std::string ipopt_unsupported_reason(const FalsifyProblem& pr) {
  const std::string combination = std::string("system ") + to_string(pr.system) + ", objective " +
                                  to_string(pr.objective) + ", class " +
                                  to_string(pr.disturbance.kind);
  const std::string allowed =
      " (ipopt transcribes error-system with peak-position-error and inner-loop with "
      "peak-eso-error, m1 or zeta-peak, on the classes piecewise-constant, piecewise-linear "
      "and sinusoids)";
  const bool error = pr.system == FalsifySystem::kErrorSystem;
  const bool objective_ok = error ? pr.objective == FalsifyObjective::kPeakPositionError
                                  : (pr.objective == FalsifyObjective::kPeakEsoError ||
                                     pr.objective == FalsifyObjective::kM1 ||
                                     pr.objective == FalsifyObjective::kZetaPeak);
  if (!objective_ok) return "method = ipopt: does not apply to " + combination + allowed;
  if (pr.disturbance.kind == DisturbanceClassKind::kSinusoids) {
    if (pr.disturbance.sinusoids > kMaxIpoptSinusoids) {
      return "method = ipopt: sinusoids = " + std::to_string(pr.disturbance.sinusoids) +
             " is more than the " + std::to_string(kMaxIpoptSinusoids) +
             " sinusoids ipopt transcribes (" + combination + ")";
    }
    const Grid g = grid_of(pr);
    if (!error && g.steps < 2)
      return "method = ipopt: the horizon needs at least 2 samples (" + combination + ")";
    return "";  // single shooting over the whole horizon
  }
  const Grid g = grid_of(pr);
  // The inner loop's objective sample is one before a piece's end: pieces of >= 2 samples.
  const long min_per_piece = error ? 1 : 2;
  if (g.steps % pr.disturbance.pieces != 0 || g.per_piece < min_per_piece) {
    return "method = ipopt: pieces = " + std::to_string(pr.disturbance.pieces) +
           " must divide the " + std::to_string(g.steps) +
           (error ? " RK4 steps" : " controller samples") +
           " of the horizon into pieces of at least " + std::to_string(min_per_piece) + " (" +
           combination + ")";
  }
  return "";
}

int transcription_state_count(const FalsifyProblem& pr) {
  return pr.system == FalsifySystem::kErrorSystem ? 2 : 4;
}

int transcription_piece_control_count(const FalsifyProblem& pr) {
  return is_piecewise_linear(pr) ? 2 : 1;
}

std::vector<double> transcription_initial_state(const FalsifyProblem& pr) {
  if (pr.system == FalsifySystem::kErrorSystem) return {pr.error.e1_0, pr.error.e2_0};
  return {0.0, 0.0, 0.0, pr.inner.f0};  // the inner loop starts at rest, ESO at z = 0
}

namespace {
std::array<double, 4> as_state(const FalsifyProblem& pr, const std::vector<double>& state,
                               const std::vector<double>& controls) {
  require(int(state.size()) == transcription_state_count(pr), "state size", state.size(),
          std::to_string(transcription_state_count(pr)));
  require(int(controls.size()) == transcription_piece_control_count(pr), "controls size",
          controls.size(), std::to_string(transcription_piece_control_count(pr)));
  std::array<double, 4> s{0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < state.size(); ++i) s[i] = state[i];
  return s;
}
}  // namespace

std::vector<double> transcription_piece_value(const FalsifyProblem& pr, long piece,
                                              const std::vector<double>& state,
                                              const std::vector<double>& controls) {
  const std::array<double, 4> s = as_state(pr, state, controls);
  const Grid g = grid_of(pr);
  const auto next = piece_value(pr, g, piece, g.per_piece, s, controls.front(), controls.back());
  return std::vector<double>(next.begin(), next.begin() + long(state.size()));
}

PieceJacobian transcription_piece_jacobian(const FalsifyProblem& pr, long piece,
                                           const std::vector<double>& state,
                                           const std::vector<double>& controls) {
  const std::array<double, 4> s = as_state(pr, state, controls);
  const Grid g = grid_of(pr);
  const int ns = int(state.size()), nc = int(controls.size());
  const AdPiece a = seed_piece(ns, nc, s, controls.front(), controls.back());
  const auto next = advance_piece<PieceAd>(pr, g, piece, g.per_piece, a.x, a.c0, a.c1);
  PieceJacobian r;
  for (int i = 0; i < ns; ++i) {
    r.next.push_back(next[std::size_t(i)].value());
    std::vector<double> row;
    for (int q = 0; q < ns + nc; ++q) row.push_back(next[std::size_t(i)].derivatives()[q]);
    r.jacobian.push_back(row);
  }
  return r;
}

double transcription_sinusoid_end_quantity(const FalsifyProblem& pr, const std::vector<double>& p) {
  return sinusoid_end_quantity<double>(pr, grid_of(pr), p);
}

std::vector<double> transcription_sinusoid_gradient(const FalsifyProblem& pr,
                                                    const std::vector<double>& p) {
  require(int(p.size()) <= 3 * kMaxIpoptSinusoids, "parameters", p.size(),
          "at most " + std::to_string(3 * kMaxIpoptSinusoids) + " (ipopt's sinusoids)");
  std::vector<SineAd> a;
  for (std::size_t i = 0; i < p.size(); ++i)
    a.push_back(make_variable_n<3 * kMaxIpoptSinusoids>(p[i], int(i)));
  const SineAd q = sinusoid_end_quantity<SineAd>(pr, grid_of(pr), a);
  std::vector<double> g(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) g[i] = q.derivatives()[Eigen::Index(i)];
  return g;
}

TranscriptionResult transcribe_worst_case(const FalsifyProblem& pr, const TranscriptionOptions& o) {
  const std::string why = ipopt_unsupported_reason(pr);
  if (!why.empty()) throw InvalidInput(why);
  TranscriptionResult plus = solve_one_sign(pr, o, 1.0);
  // Odd symmetry: from rest with no reference (error system from x̃ = 0; inner loop with v = 0
  // and f0 = 0), d -> -d maps every trajectory to its mirror, so the minimising sign is the
  // maximising one mirrored and need not be solved.
  const bool odd = pr.system == FalsifySystem::kErrorSystem
                       ? pr.error.e1_0 == 0.0 && pr.error.e2_0 == 0.0
                       : pr.inner.v_amplitude == 0.0 && pr.inner.f0 == 0.0;
  if (odd) {
    plus.status = "+: " + plus.status + "; -: mirror of + (odd symmetry)";
    return plus;
  }
  TranscriptionResult minus = solve_one_sign(pr, o, -1.0);
  const auto resimulated = [&pr](const TranscriptionResult& t) {
    return t.parameters.empty() ? -std::numeric_limits<double>::infinity()
                                : evaluate(pr, t.parameters).value;
  };
  TranscriptionResult best = resimulated(minus) > resimulated(plus) ? minus : plus;
  best.status = "+: " + plus.status + "; -: " + minus.status;
  best.iterations = plus.iterations + minus.iterations;
  best.function_evaluations = plus.function_evaluations + minus.function_evaluations;
  if (best.error.empty()) best.error = plus.error.empty() ? minus.error : plus.error;
  return best;
}

}  // namespace qc
