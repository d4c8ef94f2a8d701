// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The trajectories along which the Lyapunov claims are checked, one trajectory at a time and
/// without storing it (each sample is checked as it is produced):
///  (a) the position error system (7)-(9) alone, RK4 at a fixed step, optionally with an
///      additive acceleration perturbation d: x̃1' = x̃2, x̃2' = τ - ẍ^d + d;
///  (b) the ADRC inner loop (14)-(20) alone: plant x1' = f + b_true·u with f' = ω(t) bounded,
///      controlled by the real qc::AdrcAxisController::step_rate sampled at T with zero-order
///      hold (the code the simulator runs);
///  (c) the full closed loop of qc::simulate (sim/closed_loop.h), read through its observer.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "control/attitude.h"
#include "lyapunov/fast_atan.h"
#include "lyapunov/position_lyapunov.h"
#include "scenario/scenario.h"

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
/// the RK4 stage at this state has already computed.
struct ErrorPoint {
  double e1, e2, atan_s, atan_w, accel;
};

/// A candidate's value and derivatives at a sample: V, V' along the sampled system
/// (∇V · (x̃2, x̃2')), and the closed form that the proof claims for V' (= along for a
/// candidate without a closed form).
struct CandidateValue {
  double v, dot_along, closed;
};

/// V1 of Theorem 1 as a candidate (reuses the stage's atan values).
struct V1Candidate {
  PositionAxisGains g;
  CandidateValue operator()(const ErrorPoint& p) const {
    const double s = g.k * p.e1 + g.l * p.e2;
    const double w = g.l * p.e2;
    const double v = g.m * atan_antiderivative_given_atan(s, p.atan_s) +
                     g.n * atan_antiderivative_given_atan(w, p.atan_w) + 0.5 * g.k * p.e2 * p.e2;
    const double g1 = g.m * g.k * p.atan_s;
    const double g2 = g.m * g.l * p.atan_s + g.n * g.l * p.atan_w + g.k * p.e2;
    return {v, g1 * p.e2 + g2 * p.accel,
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

/// Simulates `L` trajectories of the error system in lockstep with RK4 and checks `candidate`
/// at every sample. All runs must share gains, step, horizon, perturbation and radius (they
/// differ in the initial state). Running independent trajectories side by side lets the
/// processor overlap their arctangent chains (the loop is latency bound). No allocation unless
/// a sink is given: `series` receives lane 0's rows, `points` (an array of L vectors) every
/// `point_stride`-th (x̃1, x̃2, V') of each lane.
template <int L, class Candidate>
void run_error_system_lanes(const ErrorSystemRun* runs, const Candidate& candidate,
                            ErrorSystemStats* out, std::vector<ErrorSeriesRow>* series = nullptr,
                            std::vector<std::array<double, 3>>* points = nullptr,
                            long point_stride = 100) {
  const ErrorSystemRun& run0 = runs[0];
  const PositionAxisGains& g = run0.gains;
  const double h = run0.step_s;
  const double d = run0.accel_perturbation;
  const long n = std::lround(run0.horizon_s / h);
  // x̃2' = τ - ẍ^d (+ d): (9) with ẍ^d moved to the left, on the fast-atan scalar.
  const auto accel = [&g, d](double x1, double x2) {
    return position_virtual_control(g, FastAtanReal(x1), FastAtanReal(x2), 0.0).v + d;
  };
  double e1[L], e2[L], v_km2[L], v_km1[L], closed_km1[L], e1_km1[L], e2_km1[L];
  double as1[L], aw1[L], a1[L];
  for (int i = 0; i < L; ++i) {
    out[i] = ErrorSystemStats{};
    e1[i] = runs[i].e1_0;
    e2[i] = runs[i].e2_0;
    v_km2[i] = v_km1[i] = closed_km1[i] = e1_km1[i] = e2_km1[i] = kNaN;
  }
  for (long k = 0; k <= n; ++k) {
    const double t = double(k) * h;
    // Stage 1 at the current state; its atan values also serve V and V' (no recomputation).
    for (int i = 0; i < L; ++i) {
      as1[i] = atan_fast(g.k * e1[i] + g.l * e2[i]);
      aw1[i] = atan_fast(g.l * e2[i]);
      a1[i] = accel(e1[i], e2[i]);
    }
    for (int i = 0; i < L; ++i) {
      ErrorSystemStats& st = out[i];
      const long traj = runs[i].trajectory;
      const CandidateValue cv = candidate(ErrorPoint{e1[i], e2[i], as1[i], aw1[i], a1[i]});
      ++st.samples;
      if (!std::isfinite(cv.v) || !std::isfinite(cv.dot_along)) st.finite = false;
      const double norm = std::fmax(std::abs(e1[i]), std::abs(e2[i]));
      const SamplePoint here{t, {e1[i], e2[i], kNaN, kNaN}, cv.dot_along};
      st.max_abs_closed = std::fmax(st.max_abs_closed, std::abs(cv.closed));
      if (norm > run0.origin_radius) {
        ++st.samples_away;
        st.v_nonpositive.offer(-cv.v, SamplePoint{t, here.x, cv.v}, traj);
        st.vdot_max.offer(cv.dot_along, here, traj);
        if (cv.dot_along >= 0.0) st.vdot_nonneg_norm.offer(norm, here, traj);
      }
      double diff = kNaN;
      if (k >= 2) {
        diff = (cv.v - v_km2[i]) / (2.0 * h);  // central difference at k-1, error O(h²)
        st.disagreement.offer(
            std::abs(closed_km1[i] - diff),
            SamplePoint{t - h, {e1_km1[i], e2_km1[i], kNaN, kNaN}, closed_km1[i] - diff}, traj);
      }
      if (series != nullptr && i == 0) {
        series->push_back({t, e1[i], e2[i], cv.v, cv.dot_along, cv.closed, kNaN});
        if (k >= 2) (*series)[std::size_t(k - 1)].differenced = diff;
      }
      if (points != nullptr && k % point_stride == 0)
        points[i].push_back({e1[i], e2[i], cv.dot_along});
      v_km2[i] = v_km1[i];
      v_km1[i] = cv.v;
      closed_km1[i] = cv.closed;
      e1_km1[i] = e1[i];
      e2_km1[i] = e2[i];
    }
    if (k == n) break;
    // RK4 stages 2-4, lane by lane within each stage.
    double k2x[L], k2v[L], k3x[L], k3v[L], k4x[L], k4v[L];
    for (int i = 0; i < L; ++i) {
      k2x[i] = e2[i] + 0.5 * h * a1[i];
      k2v[i] = accel(e1[i] + 0.5 * h * e2[i], k2x[i]);
    }
    for (int i = 0; i < L; ++i) {
      k3x[i] = e2[i] + 0.5 * h * k2v[i];
      k3v[i] = accel(e1[i] + 0.5 * h * k2x[i], k3x[i]);
    }
    for (int i = 0; i < L; ++i) {
      k4x[i] = e2[i] + h * k3v[i];
      k4v[i] = accel(e1[i] + h * k3x[i], k4x[i]);
    }
    for (int i = 0; i < L; ++i) {
      e1[i] += h / 6.0 * (e2[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
      e2[i] += h / 6.0 * (a1[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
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
inline constexpr int kErrorSystemLanes = 4;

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
  double e_growth = 0.0;            ///< largest |e| of the last quarter / largest before it
  bool eso_growing = false;         ///< e_growth above the subsystems.cc growth factor
  double omega_max = 0.0;           ///< max |f'| (differenced f) after settle_s [rad/s³]
  double omega_rms = 0.0;
  bool finite = true;
};

/// Runs one inner-loop trajectory: the real AdrcAxisController::step_rate at T, plant
/// x1' = f(t) + b_true·u integrated exactly over each held interval.
InnerLoopStats run_inner_loop(const InnerLoopRun& run,
                              std::vector<InnerSeriesRow>* series = nullptr);

/// Checks Theorem 2 along a recorded series (shared by the ideal inner loop and the full
/// loop): M1 after `settle_s`, ζ0*, V3' outside ζ0*, ESO errors, ω = f' by differencing.
/// Fills the v3_dot_differenced column (central difference of V3).
InnerLoopStats analyse_inner_series(std::vector<InnerSeriesRow>& rows, const AdrcAxisParams& params,
                                    double settle_s, double zeta0_target, long trajectory);

}  // namespace qc
