// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The trajectories along which the Lyapunov claims are checked, one trajectory at a time and
/// without storing it (each sample is checked as it is produced):
///  (a) the position error system (7)-(9) alone, RK4 at a fixed step (the one Odeint step of
///      loops/error_system.h), optionally with an
///      additive acceleration perturbation d: x̃1' = x̃2, x̃2' = τ - ẍ^d + d;
///  (b) the ADRC inner loop (14)-(20) alone: plant x1' = f + b_true·u with f' = ω(t) bounded,
///      the sampled loop of loops/inner_loop.h (the real qc::AdrcAxisController::step_rate
///      sampled at T with zero-order hold, the code the simulator runs);
///  (c) the full closed loop of qc::simulate (sim/closed_loop.h), read through its observer.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/control/error_systems.h"
#include "quadcert/core/simd_scalar.h"
#include "quadcert/loops/error_system.h"
#include "quadcert/loops/inner_loop.h"
#include "quadcert/loops/position_lyapunov.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One sample: time, up to 4 state coordinates, and the value judged there.
struct SamplePoint {
  double t_s = kNaN;
  std::array<double, 4> x{kNaN, kNaN, kNaN, kNaN};
  double value = kNaN;
};

/// Keeps the sample with the largest key (first one on ties: deterministic).
struct MaxTracker {
  double key = -std::numeric_limits<double>::infinity();
  SamplePoint at{};
  long trajectory = -1;
  bool has() const { return trajectory >= 0; }
  void offer(double k, const SamplePoint& p, long traj) {
    if (k > key) {
      key = k;
      at = p;
      trajectory = traj;
    }
  }
  void merge(const MaxTracker& o) {
    if (o.has() && o.key > key) *this = o;
  }
};

// ---------------------------------------------------------------------------------------------
// (a) the position error system

/// What a candidate Lyapunov function sees at a sample of the error system: the state, the
/// acceleration error x̃2' of the sampled system, and atan(k x̃1 + l x̃2), atan(l x̃2), which
/// the RK4 stage at this state has already computed. `S` is double, or qc::Fast<W> for W
/// lanes at once.
template <class S>
struct ErrorPointOf {
  S e1, e2, atan_s, atan_w, accel;
};
using ErrorPoint = ErrorPointOf<double>;

/// A candidate's value and derivatives at a sample: V, V' along the sampled system
/// (∇V · (x̃2, x̃2')), and the closed form that the proof claims for V' (= along for a
/// candidate without a closed form).
template <class S>
struct CandidateValueOf {
  S v, dot_along, closed;
};
using CandidateValue = CandidateValueOf<double>;

/// V1 of Theorem 1 as a candidate (reuses the stage's atan values). Templated on the scalar:
/// the checker runs it on qc::Fast<W> (W lanes, fast atan and log1p).
struct V1Candidate {
  PositionAxisGains g;
  template <class S>
  CandidateValueOf<S> operator()(const ErrorPointOf<S>& p) const {
    const S v = position_v1_given_atans(g, p.e1, p.e2, p.atan_s, p.atan_w);
    const std::array<S, 2> grad = position_v1_gradient_given_atans(g, p.e2, p.atan_s, p.atan_w);
    return {v, grad[0] * p.e2 + grad[1] * p.accel,
            position_v1_dot_closed_form_given_atan(g, p.e2, p.atan_s, p.atan_w)};
  }
};

struct ErrorSystemRun {
  PositionAxisGains gains{};
  double e1_0 = 0.0;                ///< x̃1(0) [m]
  double e2_0 = 0.0;                ///< x̃2(0) [m/s]
  double step_s = 1e-3;             ///< RK4 step h [s]
  double horizon_s = 20.0;          ///< [s]
  double accel_perturbation = 0.0;  ///< d added to x̃2' [m/s²] (0: the system of Theorem 1)
  double origin_radius = 1e-6;      ///< "away from the origin": max(|x̃1|, |x̃2|) > this
  long trajectory = 0;              ///< index reported with counterexamples
};

/// Per-trajectory findings (reduced in index order across trajectories).
struct ErrorSystemStats {
  long samples = 0;             ///< samples visited
  long samples_away = 0;        ///< samples with max(|x̃1|, |x̃2|) > origin_radius
  MaxTracker v_nonpositive;     ///< key = -V at away samples (V <= 0 iff key >= 0)
  MaxTracker vdot_max;          ///< key = V' along the system at away samples
  MaxTracker vdot_nonneg_norm;  ///< key = max(|x̃1|,|x̃2|) of samples with V' >= 0
  MaxTracker disagreement;      ///< key = |closed form - central difference of V|
  double max_abs_closed = 0.0;  ///< scale of V' along the trajectory
  bool finite = true;
  void merge(const ErrorSystemStats& o);
};

/// One row of a stored error-system time series (replay and plots).
struct ErrorSeriesRow {
  double t_s, e1, e2, v, dot_along, closed, differenced;
};

namespace detail {

/// Per-lane MaxTracker of one pack of PW lanes: the best key and what the tracker reports of
/// it; a lane takes a sample when `take` is set and its key is larger (first one on ties, as
/// MaxTracker). `ValueIsKey` = +1 or -1: the reported value is ±key (no value kept), 0: kept.
template <int ValueIsKey = 0, int PW = 2>
struct MaxTrackerPack {
  using D = SimdD<PW>;
  D key = splat<PW>(-std::numeric_limits<double>::infinity());
  D t = splat<PW>(kNaN), e1 = splat<PW>(kNaN), e2 = splat<PW>(kNaN), value = splat<PW>(kNaN);
  void offer(SimdI<PW> take, D k, D t_s, D x1, D x2, D val) {
    const SimdI<PW> m = take & (k > key);
    key = select<PW>(m, k, key);
    t = select<PW>(m, t_s, t);
    e1 = select<PW>(m, x1, e1);
    e2 = select<PW>(m, x2, e2);
    if constexpr (ValueIsKey == 0) value = select<PW>(m, val, value);
  }
  /// Lane `j` as a MaxTracker (no sample taken: the default one).
  MaxTracker lane(int j, long trajectory) const {
    MaxTracker r;
    if (key[j] > r.key) {
      r.key = key[j];
      const double val = ValueIsKey > 0 ? key[j] : (ValueIsKey < 0 ? -key[j] : value[j]);
      r.at = SamplePoint{t[j], {e1[j], e2[j], kNaN, kNaN}, val};
      r.trajectory = trajectory;
    }
    return r;
  }
};

/// Calls a candidate on the lanes of V = qc::Fast<W, PW>: directly if it accepts V, else lane by
/// lane.
template <class V, class Candidate>
CandidateValueOf<V> candidate_lanes(const Candidate& c, const ErrorPointOf<V>& p) {
  constexpr int W = V::kParts * V::kPackWidth;
  if constexpr (std::is_invocable_v<const Candidate&, const ErrorPointOf<V>&>) {
    return c(p);
  } else {
    CandidateValueOf<V> r;
    for (int j = 0; j < W; ++j) {
      const CandidateValue cj = c(ErrorPoint{p.e1.lane(j), p.e2.lane(j), p.atan_s.lane(j),
                                             p.atan_w.lane(j), p.accel.lane(j)});
      r.v.set_lane(j, cj.v);
      r.dot_along.set_lane(j, cj.dot_along);
      r.closed.set_lane(j, cj.closed);
    }
    return r;
  }
}

}  // namespace detail

/// Simulates `L` trajectories of the error system in lockstep with Odeint's RK4 and checks
/// `candidate` at every sample. All runs must share gains, step, horizon, perturbation and radius
/// (they differ in the initial state). The lanes are qc::Fast<W, PW> (W = L rounded up to PW,
/// padded with copies of lane 0; W/PW registers of PW lanes per quantity, whose dependency
/// chains interleave; PW = 2 is SSE2, PW = 4 needs a caller compiled for AVX2, see
/// run_error_system_block); every lane runs the same instructions, so a trajectory's results
/// do not depend on L, on its lane or on PW. No allocation unless a sink is given: `series`
/// receives lane 0's rows, `points` (an array of L vectors) every `point_stride`-th
/// (x̃1, x̃2, V') of each lane.
template <int L, class Candidate, int PW = 2>
void run_error_system_lanes(const ErrorSystemRun* runs, const Candidate& candidate,
                            ErrorSystemStats* out, std::vector<ErrorSeriesRow>* series = nullptr,
                            std::vector<std::array<double, 3>>* points = nullptr,
                            long point_stride = 100) {
  static_assert(L >= 1 && (L == 1 || L % PW == 0), "lanes: 1 or a multiple of the pack width");
  constexpr int W = L < PW ? PW : L;  // lanes computed
  constexpr int P = W / PW;           // registers per quantity
  using V = Fast<W, PW>;
  using D = SimdD<PW>;
  using I = SimdI<PW>;
  const ErrorSystemRun& run0 = runs[0];
  const PositionAxisGains& g = run0.gains;
  const double h = run0.step_s;
  const V d = run0.accel_perturbation;
  const D radius = splat<PW>(run0.origin_radius);
  const long n = std::lround(run0.horizon_s / h);
  // x̃2' = τ - ẍ^d (+ d): the error system (7)-(9) of control/error_systems.h, on every lane
  // at once (stage 1 below reuses the arctangents V1 needs; stages 2-4 are Odeint's).
  V e1, e2;
  for (int j = 0; j < W; ++j) {
    const ErrorSystemRun& r = runs[j < L ? j : 0];
    e1.set_lane(j, r.e1_0);
    e2.set_lane(j, r.e2_0);
  }
  const D nan = splat<PW>(kNaN), zero = splat<PW>(0.0);
  const I none = I{}, all = ~none;
  D v_km2[P], v_km1[P], closed_km1[P], e1_km1[P], e2_km1[P], max_abs_closed[P];
  I finite[P], away[P];
  for (int p = 0; p < P; ++p) {
    v_km2[p] = v_km1[p] = closed_km1[p] = e1_km1[p] = e2_km1[p] = nan;
    max_abs_closed[p] = zero;
    finite[p] = all;
    away[p] = none;
  }
  detail::MaxTrackerPack<-1, PW> v_nonpositive[P];  // key -V, value V
  detail::MaxTrackerPack<1, PW> vdot_max[P];        // key = value = V'
  detail::MaxTrackerPack<0, PW> vdot_nonneg_norm[P], disagreement[P];
  for (long k = 0; k <= n; ++k) {
    const double t = double(k) * h;
    const D tv = splat<PW>(t), tv_prev = splat<PW>(t - h);
    // Stage 1 at the current state: its two arctangents give the acceleration of (9) and
    // serve V and V' (each evaluated once).
    const V as = atan(sliding_argument(g, e1, e2));
    const V aw = atan(velocity_argument(g, e2));
    const V a1 = position_law_from_atans(g, as, aw, 0.0) + d;
    const CandidateValueOf<V> cv =
        detail::candidate_lanes<V>(candidate, ErrorPointOf<V>{e1, e2, as, aw, a1});
    for (int p = 0; p < P; ++p) {
      const D x1 = e1.part[p], x2 = e2.part[p];
      const D v = cv.v.part[p], dot = cv.dot_along.part[p], closed = cv.closed.part[p];
      finite[p] &= ((v - v) == zero) & ((dot - dot) == zero);
      const D norm = fmax_lanes<PW>(abs_lanes<PW>(x1), abs_lanes<PW>(x2));
      max_abs_closed[p] = fmax_lanes<PW>(max_abs_closed[p], abs_lanes<PW>(closed));
      const I is_away = norm > radius;
      away[p] -= is_away;  // a true lane is -1
      v_nonpositive[p].offer(is_away, -v, tv, x1, x2, v);
      vdot_max[p].offer(is_away, dot, tv, x1, x2, dot);
      vdot_nonneg_norm[p].offer(is_away & (dot >= zero), norm, tv, x1, x2, dot);
      if (k >= 2) {
        const D diff = (v - v_km2[p]) / (2.0 * h);  // central difference at k-1, error O(h²)
        const D dev = closed_km1[p] - diff;
        disagreement[p].offer(all, abs_lanes<PW>(dev), tv_prev, e1_km1[p], e2_km1[p], dev);
        if (series != nullptr && p == 0) (*series)[std::size_t(k - 1)].differenced = diff[0];
      }
      if (series != nullptr && p == 0)
        series->push_back({t, x1[0], x2[0], v[0], dot[0], closed[0], kNaN});
      if (points != nullptr && k % point_stride == 0) {
        for (int j = 0; j < PW && PW * p + j < L; ++j)
          points[PW * p + j].push_back({x1[j], x2[j], dot[j]});
      }
      v_km2[p] = v_km1[p];
      v_km1[p] = v;
      closed_km1[p] = closed;
      e1_km1[p] = x1;
      e2_km1[p] = x2;
    }
    if (k == n) break;
    // RK4 stages 2-4: Odeint's runge_kutta4 from stage 1 above (loops/error_system.h, the
    // step falsify/ takes too); each operation covers every lane, so the chains interleave.
    const std::array<V, 2> next = error_system_rk4_step_from<V>(
        g, {e1, e2}, {e2, a1}, t, h, [&d](double) -> const V& { return d; });
    e1 = next[0];
    e2 = next[1];
  }
  for (int i = 0; i < L; ++i) {
    const int p = i / PW, j = i % PW;
    const long traj = runs[i].trajectory;
    ErrorSystemStats& st = out[i];
    st = ErrorSystemStats{};
    st.samples = n + 1;
    st.samples_away = away[p][j];
    st.v_nonpositive = v_nonpositive[p].lane(j, traj);
    st.vdot_max = vdot_max[p].lane(j, traj);
    st.vdot_nonneg_norm = vdot_nonneg_norm[p].lane(j, traj);
    st.disagreement = disagreement[p].lane(j, traj);
    st.max_abs_closed = max_abs_closed[p][j];
    st.finite = finite[p][j] != 0;
  }
}

/// Simulates one trajectory of the error system with RK4 and checks `candidate` at every
/// sample. `series` (optional) receives every row, `points` (optional) every `point_stride`-th
/// (x̃1, x̃2, V') for the heat map. No allocation unless a sink is given.
template <class Candidate>
ErrorSystemStats run_error_system(const ErrorSystemRun& run, const Candidate& candidate,
                                  std::vector<ErrorSeriesRow>* series = nullptr,
                                  std::vector<std::array<double, 3>>* points = nullptr,
                                  long point_stride = 100) {
  ErrorSystemStats st;
  run_error_system_lanes<1>(&run, candidate, &st, series, points, point_stride);
  return st;
}

/// Lanes of the lockstep error-system integration used by the checker.
inline constexpr int kErrorSystemLanes = 16;

// ---------------------------------------------------------------------------------------------
// (b) the ADRC inner loop alone

/// ω(t) = Σ_j A_j·sin(2π F_j t + φ_j): the bounded derivative of the total disturbance,
/// f(t) = f0 + Σ_j A_j/(2π F_j)·(cos φ_j - cos(2π F_j t + φ_j)), |ω| <= Σ |A_j|.
struct OmegaSignal {
  double f0 = 0.0;                    ///< f(0) [rad/s²]
  std::vector<double> amplitude;      ///< A_j [rad/s³]
  std::vector<double> frequency_hz;   ///< F_j > 0 [Hz]
  std::vector<double> phase_rad;      ///< φ_j [rad]
  double omega(double t) const;       ///< ω(t) = f'(t)
  double f(double t) const;           ///< f(t)
  double f_integral(double t) const;  ///< ∫_0^t f, for the exact plant update
  double bound() const;               ///< Σ |A_j| >= max |ω|
};

struct InnerLoopRun {
  int axis = kRoll;
  AdrcAxisParams params{};
  double b_true = 500.0;          ///< the plant's gain 1/I (Theorem 2 assumes b_true = b0)
  double sample_period_s = 1e-3;  ///< T [s]
  double horizon_s = 5.0;         ///< [s]
  double settle_s = 0.5;          ///< M1, ESO errors and the V3 checks start here [s]
  double x1_0 = 0.0;              ///< initial rate [rad/s] (the ESO starts at z = 0)
  OmegaSignal disturbance{};
  double v_amplitude = 1.0;  ///< v(t) = v_amplitude·sin(2π v_frequency t + v_phase) [rad/s]
  double v_frequency_hz = 1.0;
  double v_phase_rad = 0.0;
  double zeta0_target = 0.05;  ///< the ζ0 asked of (23) [rad/s]
  long trajectory = 0;
};

/// One row of an inner-loop (or closed-loop attitude axis) time series.
struct InnerSeriesRow {
  double t_s, v, v_dot, x1, z1, z2, f, zeta, e1, e2, v3, v3_dot_closed, v3_dot_differenced;
};

/// The ESO errors are "not growing" when the largest error of the last quarter of the checked
/// window is at most this many times the largest error before it: a factor 2 separates
/// persistent forcing (comparable peaks) from divergence (peaks that keep growing).
inline constexpr double kEsoGrowthFactor = 2.0;

/// Per-trajectory findings of Theorem 2 and the ESO on one attitude axis.
struct InnerLoopStats {
  long samples = 0;                 ///< samples at or after settle_s
  double m1 = 0.0;                  ///< max |v' + β1 e1| after settle_s [rad/s²]
  double m1_whole = 0.0;            ///< the same over the whole run (the paper's max)
  double zeta0_star = 0.0;          ///< fal⁻¹(M1/α1) for this trajectory [rad/s]
  double alpha1_min_23 = 0.0;       ///< M1/fal(ζ0_target): the α1 that (23) needs
  double alpha1_min_sampled = 0.0;  ///< max over samples with |ζ| > ζ0_target of g/fal(ζ)
  long samples_outside_zeta0 = 0;   ///< samples with |ζ| > ζ0* (after settle_s)
  MaxTracker v3dot_outside;         ///< key = differenced V3' at |ζ| > ζ0*
  MaxTracker v3dot_closed_outside;  ///< key = closed-form V3' at |ζ| > ζ0*
  MaxTracker m1_at;                 ///< where M1 is attained (key = |v' + β1 e1|)
  MaxTracker e1_max, e2_max;        ///< key = |e1|, |e2| after settle_s
  MaxTracker zeta_max;              ///< key = |ζ| after settle_s
  double e_growth = 0.0;            ///< largest |e| of the last quarter / largest before it
  bool eso_growing = false;         ///< e_growth above the subsystems.cc growth factor
  double omega_max = 0.0;           ///< max |f'| (differenced f) after settle_s [rad/s³]
  double omega_rms = 0.0;
  bool finite = true;
};

/// The loop's options of a run (gains, b, T and the reference v(t)).
InnerLoopOptions inner_loop_options(const InnerLoopRun& run);

/// A sample of the loop and its observables as one row of the series.
InnerSeriesRow inner_series_row(const AdrcAxisParams& params, const InnerLoopSample& s);

/// Runs one inner-loop trajectory: the sampled loop of loops/inner_loop.h (the real
/// AdrcAxisController::step_rate at T, plant x1' = f(t) + b_true·u integrated exactly over
/// each held interval) driven by run.disturbance.
InnerLoopStats run_inner_loop(const InnerLoopRun& run,
                              std::vector<InnerSeriesRow>* series = nullptr);

/// Checks Theorem 2 along a recorded series (shared by the ideal inner loop and the full
/// loop): M1 after `settle_s`, ζ0*, V3' outside ζ0*, ESO errors, ω = f' by differencing.
/// Fills the v3_dot_differenced column (central difference of V3).
InnerLoopStats analyse_inner_series(std::vector<InnerSeriesRow>& rows, const AdrcAxisParams& params,
                                    double settle_s, double zeta0_target, long trajectory);

}  // namespace qc
