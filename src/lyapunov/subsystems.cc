// SPDX-License-Identifier: MIT
#include "quadcert/lyapunov/subsystems.h"

#include <cmath>
#include <limits>

#include "quadcert/control/error_systems.h"
#include "quadcert/loops/inner_loop.h"
#include "quadcert/loops/inner_loop_lyapunov.h"
#include "quadcert/lyapunov/sinusoid.h"

namespace qc {

void ErrorSystemStats::merge(const ErrorSystemStats& o) {
  samples += o.samples;
  samples_away += o.samples_away;
  v_nonpositive.merge(o.v_nonpositive);
  vdot_max.merge(o.vdot_max);
  vdot_nonneg_norm.merge(o.vdot_nonneg_norm);
  disagreement.merge(o.disagreement);
  max_abs_closed = std::fmax(max_abs_closed, o.max_abs_closed);
  finite = finite && o.finite;
}

double OmegaSignal::omega(double t) const {
  double w = 0.0;
  for (std::size_t j = 0; j < amplitude.size(); ++j)
    w += sinusoid_value(amplitude[j], frequency_hz[j], phase_rad[j], t);
  return w;
}

double OmegaSignal::f(double t) const {
  double v = f0;
  for (std::size_t j = 0; j < amplitude.size(); ++j)
    v += sinusoid_integral(amplitude[j], frequency_hz[j], phase_rad[j], t);
  return v;
}

double OmegaSignal::f_integral(double t) const {
  double v = f0 * t;
  for (std::size_t j = 0; j < amplitude.size(); ++j)
    v += sinusoid_integral2(amplitude[j], frequency_hz[j], phase_rad[j], t);
  return v;
}

double OmegaSignal::bound() const {
  double b = 0.0;
  for (double a : amplitude) b += std::abs(a);
  return b;
}

InnerLoopOptions inner_loop_options(const InnerLoopRun& run) {
  InnerLoopOptions o;
  o.params = run.params;
  o.b_true = run.b_true;
  o.sample_period_s = run.sample_period_s;
  o.reference = {run.v_amplitude, run.v_frequency_hz, run.v_phase_rad};
  return o;
}

InnerSeriesRow inner_series_row(const AdrcAxisParams& params, const InnerLoopSample& s) {
  const InnerLoopObservables o = inner_loop_observables(params, s);
  return {s.t_s, s.v,  s.v_dot,         s.x1, s.z1, s.z2, s.f, o.zeta, o.e1,
          o.e2,  o.v3, o.v3_dot_closed, kNaN};
}

InnerLoopStats run_inner_loop(const InnerLoopRun& run, std::vector<InnerSeriesRow>* series) {
  std::vector<InnerSeriesRow> local;
  std::vector<InnerSeriesRow>& rows = series != nullptr ? *series : local;
  rows.clear();
  const double T = run.sample_period_s;
  const long n = std::lround(run.horizon_s / T);
  rows.reserve(std::size_t(n + 1));
  InnerLoopStepper loop(inner_loop_options(run));
  // The ESO starts from z = 0 as in the simulator (notes §3); the sampled x1(0) and f(0)
  // make the initial observer errors e1(0) = -x1(0), e2(0) = -f(0).
  loop.reset({run.x1_0, 0.0, 0.0});
  for (long k = 0; k <= n; ++k) {
    const double t = double(k) * T;
    const InnerLoopForcingOf<double> forcing{
        run.disturbance.f(t), run.disturbance.f_integral(t + T) - run.disturbance.f_integral(t)};
    rows.push_back(inner_series_row(run.params, loop.step(k, forcing)));
  }
  return analyse_inner_series(rows, run.params, run.settle_s, run.zeta0_target, run.trajectory);
}

InnerLoopStats analyse_inner_series(std::vector<InnerSeriesRow>& rows, const AdrcAxisParams& params,
                                    double settle_s, double zeta0_target, long trajectory) {
  InnerLoopStats st;
  const std::size_t n = rows.size();
  if (n < 3) return st;
  const double T = rows[1].t_s - rows[0].t_s;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    rows[k].v3_dot_differenced = (rows[k + 1].v3 - rows[k - 1].v3) / (2.0 * T);
  }
  // Pass 1: M1 (after settle and whole), ESO errors, ω.
  double omega_sum2 = 0.0;
  long omega_n = 0;
  const double t_end = rows[n - 1].t_s;
  const double t_last_quarter = settle_s + 0.75 * (t_end - settle_s);
  double e1_early = 0.0, e1_late = 0.0, e2_early = 0.0, e2_late = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& r = rows[k];
    // The first and last rows have no central difference (v' may be NaN there): skipped.
    if (k == 0 || k + 1 == n) continue;
    const double drive = std::abs(inner_loop_drive(params.eso, r.v_dot, r.e1));
    if (!std::isfinite(drive) || !std::isfinite(r.zeta) || !std::isfinite(r.e2)) st.finite = false;
    st.m1_whole = std::fmax(st.m1_whole, drive);
    if (r.t_s + 0.5 * T < settle_s) continue;
    ++st.samples;
    const SamplePoint p{r.t_s, {r.zeta, r.e1, r.e2, r.v_dot}, drive};
    st.m1_at.offer(drive, p, trajectory);
    st.m1 = std::fmax(st.m1, drive);
    st.e1_max.offer(std::abs(r.e1), SamplePoint{r.t_s, p.x, r.e1}, trajectory);
    st.e2_max.offer(std::abs(r.e2), SamplePoint{r.t_s, p.x, r.e2}, trajectory);
    st.zeta_max.offer(std::abs(r.zeta), SamplePoint{r.t_s, p.x, r.zeta}, trajectory);
    if (r.t_s < t_last_quarter) {
      e1_early = std::fmax(e1_early, std::abs(r.e1));
      e2_early = std::fmax(e2_early, std::abs(r.e2));
    } else {
      e1_late = std::fmax(e1_late, std::abs(r.e1));
      e2_late = std::fmax(e2_late, std::abs(r.e2));
    }
    const double w = (rows[k + 1].f - rows[k - 1].f) / (2.0 * T);
    st.omega_max = std::fmax(st.omega_max, std::abs(w));
    omega_sum2 += w * w;
    ++omega_n;
  }
  st.omega_rms = omega_n > 0 ? std::sqrt(omega_sum2 / double(omega_n)) : 0.0;
  const auto ratio = [](double late, double early) {
    if (early > 0.0) return late / early;
    return late > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  };
  st.e_growth = std::fmax(ratio(e1_late, e1_early), ratio(e2_late, e2_early));
  st.eso_growing = !(st.e_growth <= kEsoGrowthFactor);
  st.zeta0_star = condition23_zeta0(params.nlsef, st.m1);
  st.alpha1_min_23 = condition23_alpha1_min(params.nlsef, st.m1, zeta0_target);
  // Pass 2: V3' outside ζ0*, and the smallest α1 the sampled points need.
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const auto& r = rows[k];
    if (r.t_s + 0.5 * T < settle_s) continue;
    const double az = std::abs(r.zeta);
    const double drive = inner_loop_drive(params.eso, r.v_dot, r.e1);
    if (az > zeta0_target) {
      st.alpha1_min_sampled =
          std::fmax(st.alpha1_min_sampled, pointwise_alpha1_min(params.nlsef, r.zeta, drive));
    }
    if (az > st.zeta0_star) {
      ++st.samples_outside_zeta0;
      const SamplePoint p{r.t_s, {r.zeta, r.e1, r.e2, r.v_dot}, r.v3_dot_differenced};
      st.v3dot_outside.offer(r.v3_dot_differenced, p, trajectory);
      st.v3dot_closed_outside.offer(r.v3_dot_closed, SamplePoint{r.t_s, p.x, r.v3_dot_closed},
                                    trajectory);
    }
  }
  return st;
}

}  // namespace qc
