// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/closed_loop_run.h"

#include <cmath>

#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/lyapunov/trajectory_sampling.h"
#include "quadcert/model/plant.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

ClosedLoopRun run_closed_loop(const ClosedLoopSetup& base, const LyapunovCheckOptions& o, long j,
                              ClosedLoopSeries* keep) {
  const ClosedLoopSetup sc = closed_loop_setup(base, o, j);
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
  out.cause = sim.divergence.cause;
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
      if (!std::isfinite(dev)) out.accel_finite[i] = false;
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

}  // namespace qc
