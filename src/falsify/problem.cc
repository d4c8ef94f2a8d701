// SPDX-License-Identifier: MIT
#include "quadcert/falsify/problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "quadcert/control/error_systems.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/loops/error_system.h"
#include "quadcert/loops/inner_loop.h"
#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/loops/position_lyapunov.h"
#include "quadcert/lyapunov/subsystems.h"
#include "quadcert/model/fal.h"
#include "quadcert/model/plant.h"

namespace qc {

namespace {
constexpr double kDegPerRad = 180.0 / kPi;
/// The value of an objective whose domain no sample reached (v1dot with no sample at the
/// radius, v3dot with none outside ζ0*): below every value a sample can give, and finite so
/// that every optimiser can compare it.
constexpr double kUnreached = -std::numeric_limits<double>::max();
/// Steps per horizon are rounded to an integer; the horizon must be this close to a multiple
/// of the step (relative), else the problem is rejected.
constexpr double kGridTolerance = 1e-9;

/// The long sample loops of one evaluation poll the stop flag (core/interrupt.h) this often,
/// as qc::simulate does (an atomic load per 1024 samples costs nothing measurable).
constexpr long kInterruptPollSamples = 1024;

/// Throws InvalidInput when one evaluation would take more than kMaxFalsifySamples samples.
void check_samples(double horizon_s, double step_s, const std::string& key) {
  const double n = horizon_s / step_s;
  require(n <= kMaxFalsifySamples, key, step_s,
          ">= horizon_s / " + format_number(kMaxFalsifySamples) + " = " +
              format_significant(horizon_s / kMaxFalsifySamples, 3) + " s: at most " +
              format_number(kMaxFalsifySamples) + " samples per evaluation (horizon_s / " + key +
              " = " + format_significant(n, 3) +
              " here; response.csv keeps one row per sample, about 60 MB at the limit, and every "
              "evaluation simulates all of them)");
}

void check_parameter_count(const FalsifyProblem& p) {
  const double n = p.system == FalsifySystem::kClosedLoop
                       ? double(p.closed.channels.size()) * double(p.disturbance.dimension()) +
                             double(p.closed.variables.size())
                       : double(p.disturbance.dimension());
  require(n <= kMaxFalsifyParameters, "parameters", n,
          "at most " + std::to_string(kMaxFalsifyParameters) +
              " entries of the parameter vector (pieces, sinusoids x 3, per closed-loop channel, "
              "plus search variables): NLopt's populations hold 10-20 (n + 1) points of n entries "
              "and random keeps every sample");
}

const char* const kErrorAxes[3] = {"x", "y", "z"};

long steps_of(double horizon_s, double step_s, const std::string& key) {
  const double n = horizon_s / step_s;
  require(std::abs(n - std::round(n)) <= kGridTolerance * n, key, horizon_s,
          "a multiple of the step " + std::to_string(step_s) + " s");
  return std::lround(n);
}
}  // namespace

const char* to_string(FalsifySystem s) {
  switch (s) {
    case FalsifySystem::kErrorSystem:
      return "error-system";
    case FalsifySystem::kInnerLoop:
      return "inner-loop";
    case FalsifySystem::kClosedLoop:
      return "closed-loop";
  }
  return "?";
}

const char* to_string(FalsifyObjective o) {
  switch (o) {
    case FalsifyObjective::kPeakPositionError:
      return "peak-position-error";
    case FalsifyObjective::kV1dot:
      return "v1dot";
    case FalsifyObjective::kPeakEsoError:
      return "peak-eso-error";
    case FalsifyObjective::kM1:
      return "m1";
    case FalsifyObjective::kV3dot:
      return "v3dot";
    case FalsifyObjective::kZetaPeak:
      return "zeta-peak";
    case FalsifyObjective::kSpec:
      return "spec";
  }
  return "?";
}

FalsifySystem parse_falsify_system(const std::string& word) {
  if (word == "error-system") return FalsifySystem::kErrorSystem;
  if (word == "inner-loop") return FalsifySystem::kInnerLoop;
  if (word == "closed-loop") return FalsifySystem::kClosedLoop;
  throw InvalidInput("system = " + word +
                     ": unknown system (allowed: error-system, inner-loop, closed-loop)");
}

FalsifyObjective parse_falsify_objective(const std::string& word) {
  for (auto o : {FalsifyObjective::kPeakPositionError, FalsifyObjective::kV1dot,
                 FalsifyObjective::kPeakEsoError, FalsifyObjective::kM1, FalsifyObjective::kV3dot,
                 FalsifyObjective::kZetaPeak, FalsifyObjective::kSpec}) {
    if (word == to_string(o)) return o;
  }
  throw InvalidInput("objective = " + word +
                     ": unknown objective (allowed: peak-position-error, v1dot, peak-eso-error, "
                     "m1, v3dot, zeta-peak, spec)");
}

int parse_falsify_axis(FalsifySystem system, const std::string& word) {
  if (system == FalsifySystem::kClosedLoop) {
    if (word == falsify_axis_name(system, 0)) return 0;
    throw InvalidInput("axis = " + word +
                       ": system closed-loop has no axis (select channels with --set "
                       "channels=force.x,torque.roll)");
  }
  for (int i = 0; i < 3; ++i) {
    if (word == falsify_axis_name(system, i)) return i;
  }
  throw InvalidInput("axis = " + word + ": unknown axis for system " + to_string(system) +
                     (system == FalsifySystem::kErrorSystem ? " (allowed: x, y, z)"
                                                            : " (allowed: roll, pitch, yaw)"));
}

const char* falsify_axis_name(FalsifySystem system, int axis) {
  if (system == FalsifySystem::kClosedLoop) return "all";
  return system == FalsifySystem::kErrorSystem ? kErrorAxes[axis] : axis_name(axis);
}

void FalsifyProblem::validate() {
  require(axis >= 0 && axis <= 2, "axis", axis, "0, 1 or 2");
  const bool position_objective =
      objective == FalsifyObjective::kPeakPositionError || objective == FalsifyObjective::kV1dot;
  if (system == FalsifySystem::kClosedLoop || objective == FalsifyObjective::kSpec) {
    if (system != FalsifySystem::kClosedLoop) {
      throw InvalidInput(std::string("objective = spec: does not fit system ") + to_string(system) +
                         " (spec needs system closed-loop)");
    }
    if (objective != FalsifyObjective::kSpec) {
      throw InvalidInput(std::string("objective = ") + to_string(objective) +
                         ": does not fit system closed-loop (allowed: spec)");
    }
    require(!std::isinf(threshold), "threshold", threshold, "finite (or unset)");
    closed.validate();
    disturbance.horizon_s = closed.scenario.duration_s;
    disturbance.validate();
    check_parameter_count(*this);
    return;
  }
  if (system == FalsifySystem::kErrorSystem && !position_objective) {
    throw InvalidInput(std::string("objective = ") + to_string(objective) +
                       ": does not fit system error-system (allowed: peak-position-error, v1dot)");
  }
  if (system == FalsifySystem::kInnerLoop && position_objective) {
    throw InvalidInput(std::string("objective = ") + to_string(objective) +
                       ": does not fit system inner-loop (allowed: peak-eso-error, m1, v3dot, "
                       "zeta-peak)");
  }
  require(!std::isinf(threshold), "threshold", threshold, "finite (or unset)");
  if (system == FalsifySystem::kErrorSystem) {
    error.gains.validate("gains");
    require(std::isfinite(error.step_s) && error.step_s > 0.0, "step_s", error.step_s,
            "finite and > 0");
    require(std::isfinite(error.horizon_s) && error.horizon_s >= error.step_s, "horizon_s",
            error.horizon_s, "finite and >= step_s");
    check_samples(error.horizon_s, error.step_s, "step_s");
    steps_of(error.horizon_s, error.step_s, "horizon_s");
    require(
        std::isfinite(error.start_s) && error.start_s >= 0.0 && error.start_s <= error.horizon_s,
        "start_s", error.start_s, "in [0, horizon_s]");
    require_finite("e1_0", error.e1_0);
    require_finite("e2_0", error.e2_0);
    require(std::isfinite(error.radius) && error.radius > 0.0, "radius", error.radius,
            "finite and > 0");
    disturbance.horizon_s = error.horizon_s;
  } else {
    inner.params.validate("adrc");
    require(std::isfinite(inner.b_true) && inner.b_true > 0.0, "b_true", inner.b_true,
            "finite and > 0");
    require(std::isfinite(inner.sample_period_s) && inner.sample_period_s > 0.0, "sample_period_s",
            inner.sample_period_s, "finite and > 0");
    require(std::isfinite(inner.horizon_s) && inner.horizon_s > 2.0 * inner.sample_period_s,
            "horizon_s", inner.horizon_s, "finite and > 2 sample periods");
    check_samples(inner.horizon_s, inner.sample_period_s, "sample_period_s");
    require(
        std::isfinite(inner.settle_s) && inner.settle_s >= 0.0 && inner.settle_s < inner.horizon_s,
        "settle_s", inner.settle_s, "in [0, horizon_s)");
    require_finite("f0", inner.f0);
    require_finite("v_amplitude", inner.v_amplitude);
    require(std::isfinite(inner.v_frequency_hz) && inner.v_frequency_hz > 0.0, "v_frequency_hz",
            inner.v_frequency_hz, "finite and > 0");
    require(std::isfinite(inner.zeta0) && inner.zeta0 > 0.0, "zeta0", inner.zeta0,
            "finite and > 0");
    require(inner.eso_error_component == 1 || inner.eso_error_component == 2, "eso_error_component",
            inner.eso_error_component, "1 or 2");
    disturbance.horizon_s = inner.horizon_s;
  }
  disturbance.validate();
  check_parameter_count(*this);
}

double FalsifyProblem::claim_threshold() const {
  if (!std::isnan(threshold)) return threshold;
  switch (objective) {
    case FalsifyObjective::kV1dot:
    case FalsifyObjective::kV3dot:
    case FalsifyObjective::kSpec:
      return 0.0;
    case FalsifyObjective::kM1:
      return inner.params.nlsef.alpha1 *
             fal(inner.zeta0, inner.params.nlsef.sigma1, inner.params.nlsef.delta2);
    case FalsifyObjective::kZetaPeak:
      return 1.0;
    default:
      return std::numeric_limits<double>::infinity();
  }
}

std::string FalsifyProblem::claim() const {
  switch (objective) {
    case FalsifyObjective::kPeakPositionError:
      return "peak |x~1| after start_s <= threshold";
    case FalsifyObjective::kV1dot:
      return "Theorem 1 under the class: V1' < 0 wherever max(|x~1|, |x~2|) >= radius";
    case FalsifyObjective::kPeakEsoError:
      return "peak ESO error after settle_s <= threshold";
    case FalsifyObjective::kM1:
      return "condition (23) with the configured alpha1 and zeta0: M1 <= alpha1*fal(zeta0)";
    case FalsifyObjective::kV3dot:
      return "Theorem 2: V3' < 0 wherever |zeta| > zeta0* (after settle_s)";
    case FalsifyObjective::kZetaPeak:
      return "no sample reaches |zeta| > zeta0* (the V3' check is vacuous)";
    case FalsifyObjective::kSpec:
      return "spec " + closed.spec.text() + " on scenario " + closed.scenario_name +
             " (value = -robustness; above 0: the run violates the spec)";
  }
  return "";
}

std::vector<double> FalsifyProblem::lower() const {
  return system == FalsifySystem::kClosedLoop ? closed_loop_lower(closed, disturbance)
                                              : disturbance.lower();
}

std::vector<double> FalsifyProblem::upper() const {
  return system == FalsifySystem::kClosedLoop ? closed_loop_upper(closed, disturbance)
                                              : disturbance.upper();
}

std::vector<std::string> FalsifyProblem::parameter_names() const {
  return system == FalsifySystem::kClosedLoop ? closed_loop_parameter_names(closed, disturbance)
                                              : disturbance.parameter_names();
}

namespace {

// ---- closed loop -------------------------------------------------------------------------------

Evaluation evaluate_closed_loop(const FalsifyProblem& pr, const std::vector<double>& p) {
  const ClosedLoopFalsifyRun run = run_closed_loop(pr.closed, pr.disturbance, p, false);
  const double metric = spec_metric(pr.closed.spec, run.result);
  const double rho = pr.closed.spec.robustness(metric);
  Evaluation ev;
  ev.value = run.result.diverged ? kDivergedSpecValue : -rho;
  ev.finite = run.result.diverged || std::isfinite(rho);
  ev.peak_time_s = run.result.simulated_s;
  ev.extras.push_back({"metric_value", metric});
  ev.extras.push_back({"robustness", run.result.diverged ? -kDivergedSpecValue : rho});
  ev.extras.push_back({"diverged", run.result.diverged ? 1.0 : 0.0});
  ev.extras.push_back({"diverged_at_s", run.result.diverged_at_s});
  return ev;
}

// ---- error system ----------------------------------------------------------------------------

/// Runs (7)-(9) + d from the set-up's initial state; sink(t, e1, e2, d, accel) at every sample.
template <class Sink>
bool run_error_system(const ErrorSystemSetup& s, const Disturbance& dist, Sink&& sink) {
  const PositionAxisGains& g = s.gains;
  const double h = s.step_s;
  const long n = std::lround(s.horizon_s / h);
  std::array<double, 2> x{s.e1_0, s.e2_0};
  bool finite = true;
  for (long k = 0; k <= n; ++k) {
    if (k % kInterruptPollSamples == 0) throw_if_interrupted();
    const double t = double(k) * h;
    const double d = dist.value(t);
    const double accel = position_error_accel_perturbed(g, x[0], x[1], d);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(accel)) finite = false;
    sink(t, x[0], x[1], d, accel);
    if (k == n) break;
    const double t_mid = t + 0.5 * h;  // the step's own piece, also for its end stage
    x = error_system_rk4_step<double>(
        g, x, t, h, [&dist, t_mid](double ts) { return dist.value_on_piece(ts, t_mid); });
  }
  return finite;
}

Evaluation evaluate_error_system(const FalsifyProblem& pr, const Disturbance& dist) {
  Evaluation ev;
  ev.value = kUnreached;
  const ErrorSystemSetup& s = pr.error;
  const double start_sample = s.start_s - 0.5 * s.step_s;  // the first sample at t >= start_s
  long counted = 0;
  ev.finite = run_error_system(s, dist, [&](double t, double e1, double e2, double, double a) {
    double v = kUnreached;
    if (pr.objective == FalsifyObjective::kPeakPositionError) {
      if (t < start_sample) return;
      v = std::abs(e1);
    } else {
      if (std::fmax(std::abs(e1), std::abs(e2)) < s.radius) return;
      v = position_v1_dot_along(s.gains, e1, e2, a);  // V1' along the disturbed system
    }
    ++counted;
    if (v > ev.value) {
      ev.value = v;
      ev.peak_time_s = t;
    }
  });
  ev.in_domain = counted > 0;
  ev.extras.push_back({"samples_in_domain", double(counted)});
  return ev;
}

// ---- inner loop --------------------------------------------------------------------------------

/// Runs the sampled inner loop (loops/inner_loop.h) with f' = d(t) from rest, ESO at z = 0;
/// returns the rows analyse_inner_series needs.
std::vector<InnerSeriesRow> run_inner(const InnerLoopSetup& s, const Disturbance& dist) {
  const double T = s.sample_period_s;
  const long n = std::lround(s.horizon_s / T);
  std::vector<InnerSeriesRow> rows;
  rows.reserve(std::size_t(n + 1));
  InnerLoopStepper loop(inner_loop_options(s));
  for (long k = 0; k <= n; ++k) {
    if (k % kInterruptPollSamples == 0) throw_if_interrupted();
    const double t = double(k) * T;
    // f = f0 + ∫ω, and the plant's ∫f = f0·T + ∫∫ω over the period (exact).
    const InnerLoopForcingOf<double> forcing{
        s.f0 + dist.integral(t), s.f0 * T + (dist.integral2(t + T) - dist.integral2(t))};
    rows.push_back(inner_series_row(s.params, loop.step(k, forcing)));
  }
  return rows;
}

Evaluation evaluate_inner_loop(const FalsifyProblem& pr, const Disturbance& dist) {
  const InnerLoopSetup& s = pr.inner;
  std::vector<InnerSeriesRow> rows = run_inner(s, dist);
  const InnerLoopStats st = analyse_inner_series(rows, s.params, s.settle_s, s.zeta0, 0);
  Evaluation ev;
  ev.finite = st.finite;
  double zeta_max = 0.0, zeta_t = 0.0;
  for (const auto& r : rows) {
    if (r.t_s + 0.5 * s.sample_period_s < s.settle_s) continue;
    if (std::abs(r.zeta) > zeta_max) {
      zeta_max = std::abs(r.zeta);
      zeta_t = r.t_s;
    }
  }
  switch (pr.objective) {
    case FalsifyObjective::kPeakEsoError: {
      const MaxTracker& m = s.eso_error_component == 1 ? st.e1_max : st.e2_max;
      ev.value = m.key;
      ev.peak_time_s = m.at.t_s;
      break;
    }
    case FalsifyObjective::kM1:
      ev.value = st.m1;
      ev.peak_time_s = st.m1_at.at.t_s;
      ev.extras.push_back({"alpha1_min_23", st.alpha1_min_23});
      ev.extras.push_back({"zeta0_star", st.zeta0_star});
      break;
    case FalsifyObjective::kV3dot:
      ev.in_domain = st.samples_outside_zeta0 > 0;
      ev.value = ev.in_domain ? st.v3dot_closed_outside.key : kUnreached;
      ev.peak_time_s = st.v3dot_closed_outside.at.t_s;
      break;
    case FalsifyObjective::kZetaPeak:
      ev.in_domain = st.zeta0_star > 0.0;
      ev.value = ev.in_domain ? zeta_max / st.zeta0_star : kUnreached;
      ev.peak_time_s = zeta_t;
      break;
    default:
      break;
  }
  ev.extras.push_back({"m1", st.m1});
  ev.extras.push_back({"zeta0_star", st.zeta0_star});
  ev.extras.push_back({"zeta_max", zeta_max});
  ev.extras.push_back({"samples_outside_zeta0_star", double(st.samples_outside_zeta0)});
  return ev;
}

}  // namespace

Evaluation evaluate(const FalsifyProblem& problem, const std::vector<double>& p) {
  throw_if_interrupted();  // every evaluation starts at a safe point
  if (problem.system == FalsifySystem::kClosedLoop) {
    Evaluation ev = evaluate_closed_loop(problem, p);
    if (!ev.finite) ev.value = kUnreached;
    return ev;
  }
  const Disturbance dist(problem.disturbance, p);
  Evaluation ev = problem.system == FalsifySystem::kErrorSystem
                      ? evaluate_error_system(problem, dist)
                      : evaluate_inner_loop(problem, dist);
  if (!ev.finite || !std::isfinite(ev.value)) {
    ev.finite = false;
    ev.value = kUnreached;
  }
  return ev;
}

std::array<const char*, 2> response_columns(const FalsifyProblem& problem) {
  if (problem.system == FalsifySystem::kErrorSystem) return {"e1_m", "e2_m_s"};
  if (problem.system == FalsifySystem::kClosedLoop) return {"position_error_m", "tilt_deg"};
  return {"zeta_rad_s", problem.inner.eso_error_component == 1 ? "eso_e1_rad_s" : "eso_e2_rad_s2"};
}

std::vector<ResponseRow> response(const FalsifyProblem& problem, const std::vector<double>& p) {
  std::vector<ResponseRow> out;
  if (problem.system == FalsifySystem::kClosedLoop) {
    const ClosedLoopFalsifyRun run = run_closed_loop(problem.closed, problem.disturbance, p, true);
    const double T = run.scenario.sample_period_s;
    for (const SampleRecord& r : run.result.log) {
      double e2 = 0.0;
      for (int i = 0; i < 3; ++i)
        e2 += square(r.state[std::size_t(kX + i)] - r.ref_position_m[std::size_t(i)]);
      double d = 0.0;
      if (!problem.closed.channels.empty()) {
        const auto k = std::size_t(std::lround(r.t_s / T));
        const int ch = problem.closed.channels[0];
        d = k < run.series.force_N.size() ? (ch < 3 ? run.series.force_N[k][std::size_t(ch)]
                                                    : run.series.torque_Nm[k][std::size_t(ch - 3)])
                                          : 0.0;
      }
      out.push_back(
          {r.t_s, d, std::sqrt(e2),
           tilt_rad(r.state[std::size_t(kPhi)], r.state[std::size_t(kTheta)]) * kDegPerRad});
    }
    return out;
  }
  const Disturbance dist(problem.disturbance, p);
  if (problem.system == FalsifySystem::kErrorSystem) {
    run_error_system(problem.error, dist, [&](double t, double e1, double e2, double d, double) {
      out.push_back({t, d, e1, e2});
    });
  } else {
    for (const auto& r : run_inner(problem.inner, dist)) {
      out.push_back(
          {r.t_s, dist.value(r.t_s), r.zeta, problem.inner.eso_error_component == 1 ? r.e1 : r.e2});
    }
  }
  return out;
}

InnerLoopOptions inner_loop_options(const InnerLoopSetup& s) {
  InnerLoopOptions o;
  o.params = s.params;
  o.b_true = s.b_true;
  o.sample_period_s = s.sample_period_s;
  o.reference = {s.v_amplitude, s.v_frequency_hz, 0.0};
  return o;
}

}  // namespace qc
