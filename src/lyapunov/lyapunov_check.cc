// SPDX-License-Identifier: MIT
#include "lyapunov/lyapunov_check.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/interrupt.h"
#include "lyapunov/inner_loop_lyapunov.h"
#include "model/plant.h"
#include "sim/closed_loop.h"

namespace qc {

namespace {

constexpr const char* kPositionAxis[3] = {"x", "y", "z"};
/// Sampler streams (the random sampler's seed mixing) of the three kinds of trajectory.
constexpr std::uint64_t kStreamError = 1, kStreamInner = 4, kStreamClosed = 7;
/// Central-difference safety factor over the truncation estimate (h·L)²/6 (see
/// v1_agreement_tolerance): the estimate bounds V''' by L²|V'|, which ignores the curvature of
/// the vector field; a factor 10 covers it for the atan field (|atan''| <= 0.65).
constexpr double kAgreementSafety = 10.0;
/// Floor of the agreement tolerance: differencing V1 at step h loses about ε·|V1|/h of
/// precision; relative to |V1'| ~ |V1|·rate this stays below 1e-9 for h >= 1e-6 s.
constexpr double kAgreementFloor = 1e-9;
/// In the full loop the closed form (which assumes ideal attitude) is asked to predict the
/// differenced V1' to within half of V1's scale along the run; beyond that it is no longer a
/// description of the loop (verdict "violated").
constexpr double kClosedLoopAgreement = 0.5;
/// b0 is "exact" when b0·I agrees with 1 to rounding of the scenario's decimal values.
constexpr double kExactB0RelTol = 1e-12;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

double v1_agreement_tolerance(const PositionAxisGains& g, double step_s) {
  // Lipschitz bound of the error-system field (x̃2, -m atan(k x̃1 + l x̃2) - n atan(l x̃2)):
  // |∂/∂x̃1| <= m k, |∂/∂x̃2| <= 1 + (m + n) l.
  const double lip = std::fmax(g.m * g.k, 1.0 + (g.m + g.n) * g.l);
  const double hl = step_s * lip;
  return std::fmax(kAgreementFloor, kAgreementSafety * hl * hl / 6.0);
}

// ---------------------------------------------------------------------------------------------
// Options

void LyapunovBoxes::validate() const {
  error_e1.validate("--box error.e1");
  error_e2.validate("--box error.e2");
  inner_x1.validate("--box inner.x1");
  inner_f0.validate("--box inner.f0");
  inner_omega_amplitude.validate("--box inner.omega_amplitude");
  inner_omega_frequency.validate("--box inner.omega_frequency");
  require(inner_omega_frequency.lo > 0.0, "--box inner.omega_frequency.lo",
          inner_omega_frequency.lo, "> 0");
  inner_v_amplitude.validate("--box inner.v_amplitude");
  inner_v_frequency.validate("--box inner.v_frequency");
  require(inner_v_frequency.lo >= 0.0, "--box inner.v_frequency.lo", inner_v_frequency.lo, ">= 0");
  inner_b_scale.validate("--box inner.b_scale");
  require(inner_b_scale.lo > 0.0, "--box inner.b_scale.lo", inner_b_scale.lo, "> 0");
  closed_position.validate("--box closed.position");
  closed_velocity.validate("--box closed.velocity");
  closed_angle.validate("--box closed.angle");
  closed_rate.validate("--box closed.rate");
}

std::vector<std::string> LyapunovBoxes::names() {
  return {"error.e1",
          "error.e2",
          "inner.x1",
          "inner.f0",
          "inner.omega_amplitude",
          "inner.omega_frequency",
          "inner.v_amplitude",
          "inner.v_frequency",
          "inner.b_scale",
          "closed.position",
          "closed.velocity",
          "closed.angle",
          "closed.rate"};
}

void LyapunovBoxes::set(const std::string& name, double lo, double hi) {
  SampleRange* boxes[] = {&error_e1,
                          &error_e2,
                          &inner_x1,
                          &inner_f0,
                          &inner_omega_amplitude,
                          &inner_omega_frequency,
                          &inner_v_amplitude,
                          &inner_v_frequency,
                          &inner_b_scale,
                          &closed_position,
                          &closed_velocity,
                          &closed_angle,
                          &closed_rate};
  const auto all = names();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i] == name) {
      *boxes[i] = {lo, hi};
      return;
    }
  }
  std::string known;
  for (const auto& n : all) known += " " + n;
  throw InvalidInput("--box " + name + ": unknown box; known:" + known);
}

TrajectorySelection parse_trajectory_selection(const std::string& name) {
  if (name == "ideal") return TrajectorySelection::kIdeal;
  if (name == "closed-loop") return TrajectorySelection::kClosedLoop;
  if (name == "all") return TrajectorySelection::kAll;
  throw InvalidInput("--trajectory = " + name + ": must be ideal, closed-loop or all");
}

std::string to_string(TrajectorySelection s) {
  switch (s) {
    case TrajectorySelection::kIdeal:
      return "ideal";
    case TrajectorySelection::kClosedLoop:
      return "closed-loop";
    default:
      return "all";
  }
}

void LyapunovCheckOptions::validate() const {
  require(samples >= 1, "--samples", samples, "an integer >= 1");
  require(closed_loop_samples >= 1, "--closed-loop-samples", closed_loop_samples,
          "an integer >= 1");
  require_positive("--horizon (error system)", error_horizon_s);
  require_positive("--horizon (inner loop)", inner_horizon_s);
  require_positive("--horizon (closed loop)", closed_horizon_s);
  require(std::isfinite(error_step_s) && error_step_s >= 0.0, "--step", error_step_s,
          "finite and >= 0 (0: the scenario's T)");
  require_finite("--accel-perturbation", accel_perturbation);
  require_positive("--origin-radius", origin_radius);
  require_positive("--closed-loop-radius", closed_loop_radius);
  require_positive("--zeta0", zeta0);
  require_non_negative("inner_settle_s", inner_settle_s);
  require_non_negative("closed_settle_s", closed_settle_s);
  require(inner_settle_s < inner_horizon_s, "inner_settle_s", inner_settle_s,
          "< the inner-loop horizon");
  require(omega_components >= 1, "omega_components", omega_components, ">= 1");
  require(threads >= 0, "--threads", threads, ">= 0");
  require(heat_map_stride >= 1, "heat_map_stride", heat_map_stride, ">= 1");
  boxes.validate();
}

long total_trajectories(const LyapunovCheckOptions& o) {
  return 6 * o.samples + o.closed_loop_samples;
}

TrajectoryRef locate_trajectory(const LyapunovCheckOptions& o, long index) {
  require(index >= 0 && index < total_trajectories(o), "--replay", index,
          "in [0, " + std::to_string(total_trajectories(o)) + ") for these --samples");
  const long n = o.samples;
  if (index < 3 * n) return {TrajectoryRef::kErrorSystem, int(index / n), index % n};
  if (index < 6 * n)
    return {TrajectoryRef::kInnerLoop, int((index - 3 * n) / n), (index - 3 * n) % n};
  return {TrajectoryRef::kClosedLoop, 0, index - 6 * n};
}

// ---------------------------------------------------------------------------------------------
// Set-ups of one trajectory

ErrorSystemRun error_system_run(const Scenario& s, const LyapunovCheckOptions& o, int axis,
                                long j) {
  const auto u =
      unit_sample(o.sampler, o.seed, kStreamError + std::uint64_t(axis), std::uint64_t(j), 2);
  ErrorSystemRun r;
  r.gains = s.position.axis[axis];
  r.e1_0 = o.boxes.error_e1.at(u[0]);
  r.e2_0 = o.boxes.error_e2.at(u[1]);
  r.step_s = o.error_step_s > 0.0 ? o.error_step_s : s.sample_period_s;
  r.horizon_s = o.error_horizon_s;
  r.accel_perturbation = o.accel_perturbation;
  r.origin_radius = o.origin_radius;
  r.trajectory = long(axis) * o.samples + j;
  return r;
}

InnerLoopRun inner_loop_run(const Scenario& s, const LyapunovCheckOptions& o, int axis, long j) {
  // Coordinates: x1, f0, v amplitude, v frequency, v phase, b scale, then per ω component
  // amplitude, frequency, phase.
  const int dim = 6 + 3 * o.omega_components;
  const auto u =
      unit_sample(o.sampler, o.seed, kStreamInner + std::uint64_t(axis), std::uint64_t(j), dim);
  const auto& b = o.boxes;
  InnerLoopRun r;
  r.axis = axis;
  r.params = s.adrc[axis];
  r.sample_period_s = s.sample_period_s;
  r.horizon_s = o.inner_horizon_s;
  r.settle_s = o.inner_settle_s;
  r.x1_0 = b.inner_x1.at(u[0]);
  r.disturbance.f0 = b.inner_f0.at(u[1]);
  r.v_amplitude = b.inner_v_amplitude.at(u[2]);
  r.v_frequency_hz = b.inner_v_frequency.at(u[3]);
  r.v_phase_rad = 2.0 * kPi * u[4];
  r.b_true = r.params.eso.b0 * b.inner_b_scale.at(u[5]);
  for (int c = 0; c < o.omega_components; ++c) {
    r.disturbance.amplitude.push_back(b.inner_omega_amplitude.at(u[6 + 3 * c]));
    r.disturbance.frequency_hz.push_back(b.inner_omega_frequency.at(u[7 + 3 * c]));
    r.disturbance.phase_rad.push_back(2.0 * kPi * u[8 + 3 * c]);
  }
  r.zeta0_target = o.zeta0;
  r.trajectory = 3 * o.samples + long(axis) * o.samples + j;
  return r;
}

Scenario closed_loop_scenario(const Scenario& s, const LyapunovCheckOptions& o, long j) {
  Scenario c = s;
  c.duration_s = o.closed_horizon_s;
  if (j == 0) return c;  // the scenario's own initial state and disturbance seed
  const auto u = unit_sample(o.sampler, o.seed, kStreamClosed, std::uint64_t(j - 1), 12);
  for (int i = 0; i < 3; ++i) {
    c.initial.position_m[i] += o.boxes.closed_position.at(u[i]);
    c.initial.velocity_m_s[i] += o.boxes.closed_velocity.at(u[3 + i]);
    c.initial.angle_rad[i] += o.boxes.closed_angle.at(u[6 + i]);
    c.initial.rate_rad_s[i] += o.boxes.closed_rate.at(u[9 + i]);
  }
  c.disturbance.seed = derive_seed(o.seed, kStreamClosed, std::uint64_t(j));
  return c;
}

// ---------------------------------------------------------------------------------------------
// The full closed loop

namespace {

/// One position axis along the full loop.
struct PositionRow {
  double t, e1, e2, accel_ref, tau, vel;
};

struct ClosedLoopRun {
  bool diverged = false;
  double diverged_at_s = kNaN;
  std::string reason;
  std::array<ErrorSystemStats, 3> v1{};  ///< dot_along = ∇V1·(x̃2, actual accel - ẍ^d)
  std::array<double, 3> accel_err_max{}, accel_err_rms{};
  std::array<MaxTracker, 3> accel_err_at{};
  std::array<InnerLoopStats, 3> inner{};
  bool adrc = true;
  long samples = 0;
};

struct ClosedLoopSeries {
  std::array<std::vector<PositionRow>, 3> pos;
  std::array<std::vector<InnerSeriesRow>, 3> att;
  std::array<std::vector<std::array<double, 3>>, 3> v1;  // V1, V1' actual, V1' closed form
  std::array<std::vector<double>, 3> v1_diff;
};

ClosedLoopRun run_closed_loop(const Scenario& base, const LyapunovCheckOptions& o, long j,
                              ClosedLoopSeries* keep = nullptr) {
  const Scenario sc = closed_loop_scenario(base, o, j);
  ClosedLoopSeries local;
  ClosedLoopSeries& ser = keep != nullptr ? *keep : local;
  const std::size_t n_expected = std::size_t(std::lround(sc.duration_s / sc.sample_period_s)) + 1;
  for (int i = 0; i < 3; ++i) {
    ser.pos[i].reserve(n_expected);
    ser.att[i].reserve(n_expected);
  }
  SimulationOptions so;
  so.keep_log = false;
  so.observer = [&ser](const SampleRecord& r) {
    for (int i = 0; i < 3; ++i) {
      ser.pos[i].push_back({r.t_s, r.state[kX + i] - r.ref_position_m[i],
                            r.state[kVx + i] - r.ref_velocity_m_s[i], r.ref_accel_m_s2[i],
                            r.virtual_accel[i], r.state[kVx + i]});
      const double x1 = r.state[kPhiDot + i];
      const double zeta = r.rate_ref_rad_s[i] - r.z1[i];
      ser.att[i].push_back({r.t_s, r.rate_ref_rad_s[i], kNaN, x1, r.z1[i], r.z2[i], r.f_true[i],
                            zeta, r.z1[i] - x1, r.z2[i] - r.f_true[i], inner_loop_v3(zeta), kNaN,
                            kNaN});
    }
  };
  const SimulationResult sim = simulate(sc, so);
  ClosedLoopRun out;
  out.diverged = sim.diverged;
  out.diverged_at_s = sim.diverged_at_s;
  out.reason = sim.diverged_reason;
  out.adrc = sc.controller == AttitudeControllerKind::kAdrc;
  const long traj = 6 * o.samples + j;
  const double T = sc.sample_period_s;
  for (int i = 0; i < 3; ++i) {
    const auto& rows = ser.pos[i];
    const std::size_t n = rows.size();
    out.samples = long(n);
    const PositionAxisGains& g = sc.position.axis[i];
    ser.v1[i].assign(n, {kNaN, kNaN, kNaN});
    ser.v1_diff[i].assign(n, kNaN);
    for (std::size_t k = 0; k < n; ++k) {
      ser.v1[i][k][0] = position_v1(g, rows[k].e1, rows[k].e2);
      ser.v1[i][k][2] = position_v1_dot_closed_form(g, rows[k].e1, rows[k].e2);
    }
    auto& st = out.v1[i];
    double sum2 = 0.0;
    long cnt = 0;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const auto& r = rows[k];
      // Realised acceleration at t_k by central difference of the velocity (error O(T²)).
      const double accel = (rows[k + 1].vel - rows[k - 1].vel) / (2.0 * T);
      const double a_err = accel - r.accel_ref;  // x̃2' of the full loop
      const double dot = position_v1_dot_along(g, r.e1, r.e2, a_err);
      ser.v1[i][k][1] = dot;
      const double diff = (ser.v1[i][k + 1][0] - ser.v1[i][k - 1][0]) / (2.0 * T);
      ser.v1_diff[i][k] = diff;
      const double closed = ser.v1[i][k][2];
      ++st.samples;
      const double norm = std::fmax(std::abs(r.e1), std::abs(r.e2));
      const SamplePoint p{r.t, {r.e1, r.e2, a_err, r.tau - r.accel_ref}, diff};
      st.max_abs_closed = std::fmax(st.max_abs_closed, std::abs(diff));
      if (!std::isfinite(diff)) st.finite = false;
      if (norm > o.origin_radius) {
        ++st.samples_away;
        st.v_nonpositive.offer(-ser.v1[i][k][0], SamplePoint{r.t, p.x, ser.v1[i][k][0]}, traj);
        st.vdot_max.offer(diff, p, traj);
        if (diff >= 0.0) st.vdot_nonneg_norm.offer(norm, p, traj);
      }
      st.disagreement.offer(std::abs(closed - diff), SamplePoint{r.t, p.x, closed - diff}, traj);
      // Ideal attitude: realised acceleration against the virtual control τ.
      const double dev = std::abs(accel - r.tau);
      out.accel_err_max[i] = std::fmax(out.accel_err_max[i], dev);
      out.accel_err_at[i].offer(dev, SamplePoint{r.t, p.x, accel - r.tau}, traj);
      sum2 += dev * dev;
      ++cnt;
    }
    out.accel_err_rms[i] = cnt > 0 ? std::sqrt(sum2 / double(cnt)) : kNaN;
    if (out.adrc) {
      auto& att = ser.att[i];
      for (std::size_t k = 1; k + 1 < att.size(); ++k) {
        att[k].v_dot = (att[k + 1].v - att[k - 1].v) / (2.0 * T);  // v' by central difference
        att[k].v3_dot_closed = inner_loop_v3_dot_closed_form(sc.adrc[i].eso, sc.adrc[i].nlsef,
                                                             att[k].zeta, att[k].v_dot, att[k].e1);
      }
      out.inner[i] = analyse_inner_series(att, sc.adrc[i], o.closed_settle_s, o.zeta0, traj);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Claims

Counterexample make_cx(const MaxTracker& m, const std::vector<std::string>& names) {
  Counterexample c;
  c.trajectory = m.trajectory;
  c.t_s = m.at.t_s;
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) c.state.emplace_back(names[i], m.at.x[i]);
  c.value = m.at.value;
  return c;
}

const std::vector<std::string> kErrorNames{"x_tilde1_m", "x_tilde2_m_s"};
const std::vector<std::string> kClosedPosNames{"x_tilde1_m", "x_tilde2_m_s", "accel_error_m_s2",
                                               "tau_minus_accel_ref_m_s2"};
const std::vector<std::string> kInnerNames{"zeta_rad_s", "e1_rad_s", "e2_rad_s2", "v_dot_rad_s2"};

void thm1_claims(std::vector<ClaimEntry>& out, const ErrorSystemStats& st,
                 const std::string& system, const std::string& axis, long trajectories,
                 const PositionAxisGains& g, double h, const LyapunovCheckOptions& o,
                 bool closed_loop) {
  {
    ClaimEntry c;
    c.id = "thm1.V1-positive-definite";
    c.system = system;
    c.axis = axis;
    c.statement = "V1 > 0 at every sampled state with max(|x~1|,|x~2|) > " + fmt(o.origin_radius);
    c.trajectories = trajectories;
    c.samples = st.samples_away;
    c.values["min_V1_away_from_origin"] = st.v_nonpositive.has() ? -st.v_nonpositive.key : kNaN;
    if (st.v_nonpositive.has() && st.v_nonpositive.key >= 0.0) {
      c.verdict = "violated";
      c.counterexample = make_cx(st.v_nonpositive, closed_loop ? kClosedPosNames : kErrorNames);
    } else {
      c.verdict = "holds";
    }
    c.plot_trajectory = st.v_nonpositive.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c;
    c.id = "thm1.V1dot-closed-form-matches-differenced";
    c.system = system;
    c.axis = axis;
    const double scale = st.max_abs_closed > 0.0 ? st.max_abs_closed : 1.0;
    const double rel = st.disagreement.has() ? st.disagreement.key / scale : 0.0;
    const double tol = v1_agreement_tolerance(g, h);
    c.statement =
        closed_loop
            ? "the proof's closed form of V1' (ideal attitude) predicts the central difference of "
              "V1 "
              "along the full loop: max |closed - differenced| / max |differenced| (holds within " +
                  fmt(tol) + ", approximately within " + fmt(kClosedLoopAgreement) + ")"
            : "max |closed form V1' - central difference of V1| / max |V1'| along the RK4 "
              "trajectory "
              "<= " +
                  fmt(tol) + " (10 (hL)^2/6, the central-difference truncation bound)";
    c.trajectories = trajectories;
    c.samples = st.samples;
    c.values["relative_disagreement"] = rel;
    c.values["tolerance"] = tol;
    c.values["max_abs_disagreement"] = st.disagreement.has() ? st.disagreement.key : 0.0;
    c.values["scale_max_abs_V1dot"] = st.max_abs_closed;
    if (rel <= tol) {
      c.verdict = "holds";
    } else if (closed_loop && rel <= kClosedLoopAgreement) {
      c.verdict = "holds-approximately";
      c.margin = rel;
    } else {
      c.verdict = "violated";
    }
    if (st.disagreement.has()) {
      c.counterexample = make_cx(st.disagreement, closed_loop ? kClosedPosNames : kErrorNames);
    }
    c.plot_trajectory = st.disagreement.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c;
    c.id = "thm1.V1dot-negative";
    c.system = system;
    c.axis = axis;
    c.trajectories = trajectories;
    c.samples = st.samples_away;
    c.statement =
        closed_loop
            ? "V1' (central difference along the full loop) < 0 at every sample with "
              "max(|x~1|,|x~2|) > " +
                  fmt(o.origin_radius) + " (holds-approximately: only outside " +
                  fmt(o.closed_loop_radius) + "; margin = the radius outside which V1' < 0)"
            : "V1' < 0 at every sampled state with max(|x~1|,|x~2|) > " + fmt(o.origin_radius);
    c.values["max_V1dot_away_from_origin"] = st.vdot_max.has() ? st.vdot_max.key : kNaN;
    c.values["radius_outside_which_V1dot_negative"] =
        st.vdot_nonneg_norm.has() ? st.vdot_nonneg_norm.key : 0.0;
    if (!st.vdot_nonneg_norm.has()) {
      c.verdict = "holds";
      c.plot_trajectory = st.vdot_max.trajectory;
    } else if (closed_loop && st.vdot_nonneg_norm.key <= o.closed_loop_radius) {
      c.verdict = "holds-approximately";
      c.margin = st.vdot_nonneg_norm.key;
      c.counterexample = make_cx(st.vdot_nonneg_norm, kClosedPosNames);
      c.plot_trajectory = st.vdot_nonneg_norm.trajectory;
    } else {
      c.verdict = "violated";
      // Ideal systems: the sample with the largest V'; full loop: the largest state with V' >= 0.
      const MaxTracker& w = closed_loop ? st.vdot_nonneg_norm : st.vdot_max;
      c.counterexample = make_cx(w, closed_loop ? kClosedPosNames : kErrorNames);
      c.plot_trajectory = w.trajectory;
    }
    out.push_back(c);
  }
}

/// Reduction of inner-loop statistics over trajectories (in index order).
struct InnerReduce {
  long trajectories = 0, samples = 0, outside = 0;
  double m1 = -1.0, m1_whole = 0.0, alpha1_min_sampled = 0.0, e_growth = 0.0, omega_max = 0.0,
         omega_rms_max = 0.0;
  InnerLoopStats worst_m1;
  MaxTracker v3dot, v3dot_closed, e1, e2, m1_at;
  bool finite = true, growing = false;
  void add(const InnerLoopStats& s) {
    ++trajectories;
    samples += s.samples;
    outside += s.samples_outside_zeta0;
    if (s.m1 > m1) {
      m1 = s.m1;
      worst_m1 = s;
      m1_at = s.m1_at;
    }
    m1_whole = std::fmax(m1_whole, s.m1_whole);
    alpha1_min_sampled = std::fmax(alpha1_min_sampled, s.alpha1_min_sampled);
    e_growth = std::fmax(e_growth, s.e_growth);
    omega_max = std::fmax(omega_max, s.omega_max);
    omega_rms_max = std::fmax(omega_rms_max, s.omega_rms);
    v3dot.merge(s.v3dot_outside);
    v3dot_closed.merge(s.v3dot_closed_outside);
    e1.merge(s.e1_max);
    e2.merge(s.e2_max);
    finite = finite && s.finite;
    growing = growing || s.eso_growing;
  }
};

void thm2_claims(std::vector<ClaimEntry>& out, const InnerReduce& r, const std::string& system,
                 const std::string& axis, const AdrcAxisParams& p, const LyapunovCheckOptions& o,
                 double settle_s) {
  const double zeta0_star = condition23_zeta0(p.nlsef, r.m1);
  const double alpha1_min = condition23_alpha1_min(p.nlsef, r.m1, o.zeta0);
  {
    ClaimEntry c;
    c.id = "thm2.condition-23";
    c.system = system;
    c.axis = axis;
    c.statement = "alpha1 > M1/fal(zeta0) for zeta0 = " + fmt(o.zeta0) +
                  " rad/s, with M1 = max |v' + beta1 e1| measured after " + fmt(settle_s) +
                  " s on every trajectory (worst trajectory reported)";
    c.trajectories = r.trajectories;
    c.samples = r.samples;
    c.values["alpha1"] = p.nlsef.alpha1;
    c.values["M1_rad_s2"] = r.m1;
    c.values["M1_whole_run_rad_s2"] = r.m1_whole;
    c.values["zeta0_target_rad_s"] = o.zeta0;
    c.values["zeta0_star_rad_s"] = zeta0_star;
    c.values["zeta0_star_note"] =
        "the smallest zeta0 that (23) allows with the configured alpha1: fal(zeta0*) = M1/alpha1";
    c.values["alpha1_min_condition_23"] = alpha1_min;
    c.values["alpha1_min_condition_23_note"] =
        "M1/fal(zeta0): the paper's (23) for the target zeta0";
    c.values["alpha1_min_sampled"] = r.alpha1_min_sampled;
    c.values["alpha1_min_sampled_note"] =
        "smallest alpha1 for which the closed-form V3' < 0 at every sampled point with |zeta| > "
        "zeta0 (on these fixed trajectories; <= the (23) value since |v'+beta1 e1| <= M1)";
    c.verdict = p.nlsef.alpha1 > alpha1_min ? "holds" : "violated";
    if (r.m1_at.has()) c.counterexample = make_cx(r.m1_at, kInnerNames);
    c.plot_trajectory = r.m1_at.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c;
    c.id = "thm2.V3dot-negative-outside-zeta0";
    c.system = system;
    c.axis = axis;
    c.statement =
        "V3' (central difference of V3 = zeta^2/2 along the sampled loop) < 0 at every "
        "sample after " +
        fmt(settle_s) + " s with |zeta| > zeta0* = fal^-1(M1/alpha1) of its trajectory";
    c.trajectories = r.trajectories;
    c.samples = r.outside;
    c.values["samples_outside_zeta0_star"] = r.outside;
    c.values["max_V3dot_differenced_outside"] = r.v3dot.has() ? r.v3dot.key : kNaN;
    c.values["max_V3dot_closed_form_outside"] = r.v3dot_closed.has() ? r.v3dot_closed.key : kNaN;
    if (r.outside == 0) c.note = "vacuous: no sample had |zeta| > zeta0* (zeta0* is large)";
    if (r.v3dot.has() && r.v3dot.key >= 0.0) {
      c.verdict = "violated";
      c.counterexample = make_cx(r.v3dot, kInnerNames);
    } else {
      c.verdict = "holds";
    }
    c.plot_trajectory = r.v3dot.has() ? r.v3dot.trajectory : r.m1_at.trajectory;
    out.push_back(c);
  }
  {
    ClaimEntry c;
    c.id = "eso.errors";
    c.system = system;
    c.axis = axis;
    c.statement = "the ESO errors e1 = z1 - x1, e2 = z2 - f stay finite and do not grow after " +
                  fmt(settle_s) + " s (largest error of the last quarter <= 2x the largest before)";
    c.trajectories = r.trajectories;
    c.samples = r.samples;
    c.values["max_abs_e1_rad_s"] = r.e1.has() ? r.e1.key : kNaN;
    c.values["max_abs_e2_rad_s2"] = r.e2.has() ? r.e2.key : kNaN;
    c.values["growth_ratio"] = r.e_growth;
    c.verdict = (r.finite && !r.growing) ? "holds" : "violated";
    if (r.e2.has()) c.counterexample = make_cx(r.e2, kInnerNames);
    c.plot_trajectory = r.e2.trajectory;
    out.push_back(c);
  }
}

ClaimEntry bounded_omega_claim(const InnerReduce& r, const std::string& system,
                               const std::string& axis, double a_priori_bound) {
  ClaimEntry c;
  c.id = "thm2.bounded-omega";
  c.kind = "assumption";
  c.system = system;
  c.axis = axis;
  c.statement = "omega = f' is bounded (Theorem 2, (15)): max |f'| by central difference of f";
  c.trajectories = r.trajectories;
  c.samples = r.samples;
  c.values["max_abs_omega_rad_s3"] = r.omega_max;
  c.values["max_rms_omega_rad_s3"] = r.omega_rms_max;
  if (std::isfinite(a_priori_bound)) c.values["a_priori_bound_rad_s3"] = a_priori_bound;
  c.verdict = std::isfinite(r.omega_max) ? "holds" : "violated";
  c.note =
      "bounded on a finite run says little by itself; the size is what M1 and the ESO errors "
      "absorb";
  return c;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool LyapunovCheckResult::any_violated() const {
  for (const auto& c : claims) {
    if (c.verdict == "violated") return true;
  }
  return false;
}

nlohmann::json LyapunovCheckResult::to_json() const {
  nlohmann::json j;
  j["trajectories"] = trajectories;
  j["threads"] = threads;
  j["wall_time_s"] = wall_time_s;
  auto& arr = j["claims"] = nlohmann::json::array();
  const auto num = [](double v) -> nlohmann::json {
    if (std::isfinite(v)) return v;
    return nullptr;
  };
  for (const auto& c : claims) {
    nlohmann::json e;
    e["id"] = c.id;
    e["kind"] = c.kind;
    e["system"] = c.system;
    e["axis"] = c.axis;
    e["statement"] = c.statement;
    e["verdict"] = c.verdict;
    if (c.verdict == "holds-approximately") e["margin"] = num(c.margin);
    e["trajectories_checked"] = c.trajectories;
    e["samples_checked"] = c.samples;
    nlohmann::json vals = nlohmann::json::object();
    for (auto it = c.values.begin(); it != c.values.end(); ++it) {
      if (it->is_number_float())
        vals[it.key()] = num(it->get<double>());
      else
        vals[it.key()] = *it;
    }
    e["values"] = vals;
    if (!c.note.empty()) e["note"] = c.note;
    if (c.counterexample) {
      const auto& x = *c.counterexample;
      nlohmann::json cx;
      cx["trajectory"] = x.trajectory ? nlohmann::json(*x.trajectory) : nlohmann::json(nullptr);
      cx["time_s"] = num(x.t_s);
      nlohmann::json st = nlohmann::json::object();
      for (const auto& [k, v] : x.state) st[k] = num(v);
      cx["state"] = st;
      cx["value"] = num(x.value);
      if (!x.replay.empty()) cx["replay"] = x.replay;
      e[c.verdict == "violated" ? "counterexample" : "worst"] = cx;
    }
    arr.push_back(e);
  }
  return j;
}

LyapunovCheckResult run_lyapunov_check(const Scenario& scenario, const LyapunovCheckOptions& o) {
  o.validate();
  scenario.validate();
  const auto start = std::chrono::steady_clock::now();
  const bool ideal = o.selection != TrajectorySelection::kClosedLoop;
  const bool closed = o.selection != TrajectorySelection::kIdeal;
  const long n = o.samples;

  // Error-system jobs are blocks of kErrorSystemLanes trajectories of one axis, integrated in
  // lockstep (the block layout depends only on the index, never on the thread count).
  std::vector<long> jobs;
  if (ideal) {
    for (int a = 0; a < 3; ++a) {
      for (long j = 0; j < n; j += kErrorSystemLanes) jobs.push_back(a * n + j);
    }
    for (long i = 3 * n; i < 6 * n; ++i) jobs.push_back(i);
  }
  if (closed)
    for (long i = 0; i < o.closed_loop_samples; ++i) jobs.push_back(6 * n + i);

  std::vector<ErrorSystemStats> err(std::size_t(ideal ? 3 * n : 0));
  std::vector<InnerLoopStats> inner(std::size_t(ideal ? 3 * n : 0));
  std::vector<ClosedLoopRun> cl(std::size_t(closed ? o.closed_loop_samples : 0));
  std::vector<std::vector<std::array<double, 3>>> heat(std::size_t(ideal ? n : 0));

  int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = int(std::min<long>(threads, std::max<long>(1, long(jobs.size()))));
  // Closed-loop runs are the longest jobs: start them first so that they do not end last.
  std::vector<long> order;
  for (long idx : jobs)
    if (idx >= 6 * n) order.push_back(idx);
  for (long idx : jobs)
    if (idx < 6 * n) order.push_back(idx);
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;  // also serialises o.progress
  std::size_t jobs_done = 0;
  const auto worker = [&] {
    try {
      for (std::size_t q; (q = next.fetch_add(1)) < order.size();) {
        throw_if_interrupted();
        const long idx = order[q];
        const TrajectoryRef ref = locate_trajectory(o, idx);
        if (ref.kind == TrajectoryRef::kErrorSystem) {
          const V1Candidate cand{scenario.position.axis[ref.axis]};
          auto* pts = ref.axis == 0 ? &heat[std::size_t(ref.j)] : nullptr;
          if (ref.j + kErrorSystemLanes <= n) {
            ErrorSystemRun runs[kErrorSystemLanes];
            for (int i = 0; i < kErrorSystemLanes; ++i)
              runs[i] = error_system_run(scenario, o, ref.axis, ref.j + i);
            run_error_system_lanes<kErrorSystemLanes>(runs, cand, &err[std::size_t(idx)], nullptr,
                                                      pts, o.heat_map_stride);
          } else {
            for (long j = ref.j; j < n; ++j) {
              err[std::size_t(idx + j - ref.j)] =
                  run_error_system(error_system_run(scenario, o, ref.axis, j), cand, nullptr,
                                   pts != nullptr ? pts + (j - ref.j) : nullptr, o.heat_map_stride);
            }
          }
        } else if (ref.kind == TrajectoryRef::kInnerLoop) {
          inner[std::size_t(idx - 3 * n)] =
              run_inner_loop(inner_loop_run(scenario, o, ref.axis, ref.j));
        } else {
          cl[std::size_t(ref.j)] = run_closed_loop(scenario, o, ref.j);
        }
        if (o.progress) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          o.progress(long(++jobs_done), long(order.size()));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = order.size();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  LyapunovCheckResult res;
  res.threads = threads;
  res.trajectories = (ideal ? 6 * n : 0) + (closed ? o.closed_loop_samples : 0);
  const double h = o.error_step_s > 0.0 ? o.error_step_s : scenario.sample_period_s;

  if (ideal) {
    for (int a = 0; a < 3; ++a) {
      ErrorSystemStats st;
      for (long j = 0; j < n; ++j) st.merge(err[std::size_t(a * n + j)]);
      thm1_claims(res.claims, st, "ideal-error-system", kPositionAxis[a], n,
                  scenario.position.axis[a], h, o, false);
    }
    for (auto& hp : heat) res.heat_points.insert(res.heat_points.end(), hp.begin(), hp.end());
    for (int a = 0; a < 3; ++a) {
      InnerReduce r;
      double bound = 0.0, bmis = 0.0;
      for (long j = 0; j < n; ++j) {
        r.add(inner[std::size_t(a * n + j)]);
        const InnerLoopRun run = inner_loop_run(scenario, o, a, j);
        bound = std::fmax(bound, run.disturbance.bound());
        bmis = std::fmax(bmis, std::abs(run.b_true / run.params.eso.b0 - 1.0));
      }
      thm2_claims(res.claims, r, "ideal-inner-loop", axis_name(a), scenario.adrc[a], o,
                  o.inner_settle_s);
      res.claims.push_back(bounded_omega_claim(r, "ideal-inner-loop", axis_name(a), bound));
      ClaimEntry c;
      c.id = "thm2.exact-b0";
      c.kind = "assumption";
      c.system = "ideal-inner-loop";
      c.axis = axis_name(a);
      c.statement =
          "the plant gain equals b0 (b_true = b0 * scale, scale from --box inner.b_scale)";
      c.trajectories = n;
      c.values["max_relative_mismatch"] = bmis;
      c.verdict = bmis <= kExactB0RelTol ? "holds" : "violated";
      res.claims.push_back(c);
    }
  }
  if (closed) {
    const long C = o.closed_loop_samples;
    // Divergence first: a run that diverged invalidates its claims.
    {
      ClaimEntry c;
      c.id = "sim.no-divergence";
      c.system = "closed-loop";
      c.axis = "all";
      c.statement = "every closed-loop run stays inside the scenario's divergence bounds for " +
                    fmt(o.closed_horizon_s) + " s";
      c.trajectories = C;
      c.verdict = "holds";
      for (long j = 0; j < C; ++j) {
        if (cl[std::size_t(j)].diverged) {
          c.verdict = "violated";
          Counterexample x;
          x.trajectory = 6 * n + j;
          x.t_s = cl[std::size_t(j)].diverged_at_s;
          c.note = cl[std::size_t(j)].reason;
          c.counterexample = x;
          c.plot_trajectory = 6 * n + j;
          break;
        }
      }
      res.claims.push_back(c);
    }
    const std::string controller = to_string(scenario.controller);
    for (int a = 0; a < 3; ++a) {
      ErrorSystemStats st;
      MaxTracker acc;
      double acc_rms = 0.0;
      for (long j = 0; j < C; ++j) {
        st.merge(cl[std::size_t(j)].v1[a]);
        acc.merge(cl[std::size_t(j)].accel_err_at[a]);
        acc_rms = std::fmax(acc_rms, cl[std::size_t(j)].accel_err_rms[a]);
      }
      thm1_claims(res.claims, st, "closed-loop", kPositionAxis[a], C, scenario.position.axis[a],
                  scenario.sample_period_s, o, true);
      ClaimEntry c;
      c.id = "thm1.ideal-attitude";
      c.kind = "assumption";
      c.system = "closed-loop";
      c.axis = kPositionAxis[a];
      c.statement =
          "the realised acceleration equals the virtual control tau (Theorem 1 assumes "
          "ideal attitude): |actual accel - tau| along the full loop (" +
          controller + ")";
      c.trajectories = C;
      c.samples = st.samples;
      c.values["max_abs_m_s2"] = acc.has() ? acc.key : kNaN;
      c.values["max_rms_m_s2"] = acc_rms;
      c.values["saturation_bound_m_s2"] = scenario.position.axis[a].saturation_bound();
      c.verdict = st.finite ? "holds-approximately" : "violated";
      c.margin = acc.has() ? acc.key : kNaN;
      if (acc.has()) c.counterexample = make_cx(acc, kClosedPosNames);
      c.plot_trajectory = acc.trajectory;
      res.claims.push_back(c);
    }
    if (scenario.controller == AttitudeControllerKind::kAdrc) {
      const VehicleParams plant = true_vehicle(scenario);
      for (int a = 0; a < 3; ++a) {
        InnerReduce r;
        for (long j = 0; j < C; ++j) r.add(cl[std::size_t(j)].inner[a]);
        thm2_claims(res.claims, r, "closed-loop", axis_name(a), scenario.adrc[a], o,
                    o.closed_settle_s);
        res.claims.push_back(bounded_omega_claim(r, "closed-loop", axis_name(a), kNaN));
        ClaimEntry c;
        c.id = "thm2.exact-b0";
        c.kind = "assumption";
        c.system = "closed-loop";
        c.axis = axis_name(a);
        const double inv_i = 1.0 / plant.inertia_kg_m2[a];
        const double rel = scenario.adrc[a].eso.b0 / inv_i - 1.0;
        c.statement =
            "b0 equals the plant's 1/I of this axis (including the scenario's inertia mismatch)";
        c.trajectories = C;
        c.values["b0"] = scenario.adrc[a].eso.b0;
        c.values["plant_inverse_inertia"] = inv_i;
        c.values["b0_times_I"] = scenario.adrc[a].eso.b0 * plant.inertia_kg_m2[a];
        c.values["relative_mismatch"] = rel;
        c.verdict = std::abs(rel) <= kExactB0RelTol ? "holds" : "violated";
        res.claims.push_back(c);
      }
    }
  }
  // The ESO condition is a statement about the gains (one entry per axis).
  for (int a = 0; a < 3; ++a) {
    const EsoGains& g = scenario.adrc[a].eso;
    ClaimEntry c;
    c.id = "eso.condition";
    c.system = "gains";
    c.axis = axis_name(a);
    c.statement =
        "beta2 > (3/4) beta1^2 on the configured ESO gains (the sufficient condition "
        "quoted from [30] after (19))";
    c.values["beta1"] = g.beta1;
    c.values["beta2"] = g.beta2;
    c.values["three_quarters_beta1_squared"] = 0.75 * g.beta1 * g.beta1;
    c.values["ratio_beta2_over_bound"] = g.beta2 / (0.75 * g.beta1 * g.beta1);
    c.verdict = g.beta2 > 0.75 * g.beta1 * g.beta1 ? "holds" : "violated";
    Counterexample x;
    x.state = {{"beta1", g.beta1}, {"beta2", g.beta2}};
    x.value = g.beta2 - 0.75 * g.beta1 * g.beta1;
    c.counterexample = x;
    c.note =
        "a sufficient condition only: proofs/eso_condition.md shows that for omega = 0 the "
        "error system (18)-(19) is globally asymptotically stable for every beta1, beta2 > 0";
    res.claims.push_back(c);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

// ---------------------------------------------------------------------------------------------
// Replay

std::string replay_trajectory_csv(const Scenario& scenario, const LyapunovCheckOptions& o,
                                  long index) {
  o.validate();
  const TrajectoryRef ref = locate_trajectory(o, index);
  std::ostringstream os;
  os.precision(12);
  if (ref.kind == TrajectoryRef::kErrorSystem) {
    const ErrorSystemRun run = error_system_run(scenario, o, ref.axis, ref.j);
    std::vector<ErrorSeriesRow> rows;
    run_error_system(run, V1Candidate{run.gains}, &rows);
    os << "t_s,x_tilde1_m,x_tilde2_m_s,V1,V1dot_along,V1dot_closed_form,V1dot_differenced\n";
    for (const auto& r : rows) {
      os << r.t_s << ',' << r.e1 << ',' << r.e2 << ',' << r.v << ',' << r.dot_along << ','
         << r.closed << ',' << r.differenced << '\n';
    }
  } else if (ref.kind == TrajectoryRef::kInnerLoop) {
    std::vector<InnerSeriesRow> rows;
    run_inner_loop(inner_loop_run(scenario, o, ref.axis, ref.j), &rows);
    os << "t_s,v_rad_s,v_dot_rad_s2,x1_rad_s,z1,z2,f_rad_s2,zeta_rad_s,e1,e2,V3,V3dot_closed_form,"
          "V3dot_differenced\n";
    for (const auto& r : rows) {
      os << r.t_s << ',' << r.v << ',' << r.v_dot << ',' << r.x1 << ',' << r.z1 << ',' << r.z2
         << ',' << r.f << ',' << r.zeta << ',' << r.e1 << ',' << r.e2 << ',' << r.v3 << ','
         << r.v3_dot_closed << ',' << r.v3_dot_differenced << '\n';
    }
  } else {
    ClosedLoopSeries ser;
    run_closed_loop(scenario, o, ref.j, &ser);
    os << "t_s";
    for (int a = 0; a < 3; ++a) {
      const std::string p = kPositionAxis[a];
      os << ',' << p << "_tilde1," << p << "_tilde2," << p << "_V1," << p << "_V1dot_actual," << p
         << "_V1dot_closed_form," << p << "_V1dot_differenced";
    }
    for (int a = 0; a < 3; ++a) {
      const std::string p = axis_name(a);
      os << ',' << p << "_zeta," << p << "_e1," << p << "_e2," << p << "_V3," << p
         << "_V3dot_closed_form," << p << "_V3dot_differenced";
    }
    os << '\n';
    for (std::size_t k = 0; k < ser.pos[0].size(); ++k) {
      os << ser.pos[0][k].t;
      for (int a = 0; a < 3; ++a) {
        os << ',' << ser.pos[a][k].e1 << ',' << ser.pos[a][k].e2 << ',' << ser.v1[a][k][0] << ','
           << ser.v1[a][k][1] << ',' << ser.v1[a][k][2] << ',' << ser.v1_diff[a][k];
      }
      for (int a = 0; a < 3; ++a) {
        const auto& r = ser.att[a][k];
        os << ',' << r.zeta << ',' << r.e1 << ',' << r.e2 << ',' << r.v3 << ',' << r.v3_dot_closed
           << ',' << r.v3_dot_differenced;
      }
      os << '\n';
    }
  }
  return os.str();
}

}  // namespace qc
