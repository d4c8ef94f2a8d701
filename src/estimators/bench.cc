// SPDX-License-Identifier: MIT
#include "quadcert/estimators/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "quadcert/control/attitude.h"
#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/core/interrupt.h"
#include "quadcert/core/parallel.h"
#include "quadcert/sim/closed_loop.h"

namespace qc {

namespace {

/// Index of the value in `v` closest to `target` on a log scale (the "default" entry).
int closest_log(const std::vector<double>& v, double target) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i) {
    if (std::abs(std::log(v[i] / target)) < std::abs(std::log(v[best] / target))) best = i;
  }
  return best;
}

std::vector<double> geometric(double lo, double hi, int n) {
  std::vector<double> out(n);
  for (int i = 0; i < n; ++i) {
    out[i] = n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  }
  return out;
}

void require_non_empty(const std::string& key, std::size_t size) {
  require(size > 0, key, size, "a non-empty list");
}

/// z2[k] (the estimate held at sample k, before update k) over a series with noise σ·n.
std::vector<double> run_estimator(const EstimatorOptions& o, const SignalSeries& s,
                                  const std::vector<double>& normal, double sigma) {
  auto est = make_estimator(o);
  est->reset(0.0, 0.0);
  const std::size_t n = s.t.size();
  std::vector<double> z2(n);
  for (std::size_t k = 0; k < n; ++k) {
    z2[k] = est->z2();
    est->update(s.x1[k] + sigma * normal[k], s.u[k]);
  }
  return z2;
}

struct Recording {
  std::vector<double> y, u, f, z2;
  SimulationResult result;
};

Recording record_closed_loop(ClosedLoopSetup scenario, double duration_s, int axis) {
  scenario.duration_s = duration_s;
  Recording rec;
  SimulationOptions so;
  so.keep_log = false;
  so.observer = [&rec, axis](const SampleRecord& r) {
    rec.y.push_back(r.measured_rate_rad_s[axis]);
    rec.u.push_back(r.torque_cmd_Nm[axis]);
    rec.f.push_back(r.f_true[axis]);
    rec.z2.push_back(r.z2[axis]);
  };
  rec.result = simulate(scenario, so);
  return rec;
}

/// Significant digits of the numbers in the findings (%g style: 1400, 2.9e+04).
constexpr int kFindingDigits = 3;

std::string fmt(double v, int precision = kFindingDigits) {
  return format_significant(v, precision, "nan");
}

}  // namespace

Omega0Match parse_omega0_match(const std::string& name, const std::string& key) {
  if (name == "beta1") return Omega0Match::kBeta1;
  if (name == "beta2-linear") return Omega0Match::kBeta2Linear;
  throw InvalidInput(key + " = \"" + name + "\": must be one of \"beta1\", \"beta2-linear\"");
}

std::string to_string(Omega0Match match) {
  return match == Omega0Match::kBeta1 ? "beta1" : "beta2-linear";
}

double matched_omega0(const EsoGains& g, Omega0Match match) {
  if (match == Omega0Match::kBeta1) return 0.5 * g.beta1;
  return std::sqrt(g.beta2 * std::pow(g.delta1, g.alpha - 1.0));
}

EstimatorOptions variant_options(const EstimatorVariant& v, const EsoGains& g, double scale,
                                 double delta1, double sample_period_s) {
  EstimatorOptions o;
  o.kind = v.kind;
  o.sample_period_s = sample_period_s;
  o.nonlinear = g;
  o.nonlinear.delta1 = delta1;
  o.nonlinear.beta1 = scale * g.beta1;
  o.nonlinear.beta2 = scale * scale * g.beta2;
  o.linear.b0 = g.b0;
  EsoGains at_delta = g;
  at_delta.delta1 = delta1;
  o.linear.omega0_rad_s = scale * matched_omega0(at_delta, v.match);
  return o;
}

void EstimatorBenchOptions::validate() const {
  require_positive("duration_s", duration_s);
  require_non_empty("sample_periods_s", sample_periods_s.size());
  for (double t : sample_periods_s) require_positive("sample_periods_s", t);
  require(threads >= 1, "threads", threads, ">= 1");
  require_non_empty("estimators", estimators.size());
  require_non_empty("omega0_match", omega0_matches.size());
  nominal.validate("gains");
  require_positive("gains.delta1", nominal.delta1);
  require_non_empty("gains.scales", gain_scales.size());
  for (double s : gain_scales) require_positive("gains.scales", s);
  require_non_empty("gains.delta1_values", delta1_values.size());
  for (double d : delta1_values) require_positive("gains.delta1_values", d);
  for (int i = 0; i < 2; ++i) {
    require_positive("map.gain_range", map_gain_range[i]);
    require_positive("map.delta1_range", map_delta1_range[i]);
    require(map_points[i] >= 1, "map.points", map_points[i], ">= 1");
  }
  require(map_gain_range[0] <= map_gain_range[1], "map.gain_range", map_gain_range[1],
          ">= its first entry");
  require(map_delta1_range[0] <= map_delta1_range[1], "map.delta1_range", map_delta1_range[1],
          ">= its first entry");
  require_positive("signals.amplitude", amplitude);
  require_finite("signals.ramp_slope", ramp_slope);
  for (double f : sine_frequencies_hz) require_positive("signals.sine_frequencies_hz", f);
  require_positive("signals.chirp_start_hz", chirp_start_hz);
  require_positive("signals.chirp_end_hz", chirp_end_hz);
  require(recorded_axis >= 0 && recorded_axis <= 2, "signals.recorded_axis", recorded_axis,
          "roll, pitch or yaw");
  require_positive("signals.recorded_duration_s", recorded_duration_s);
  require_non_empty("signals.noise_std", noise_std.size());
  for (double s : noise_std) require_non_negative("signals.noise_std", s);
  require_positive("closed_loop_duration_s", closed_loop_duration_s);
  metrics.validate("metrics");
  // Sizes that multiply work and memory (see kMaxBench* in bench.h for the reasons).
  require(duration_s <= kMaxBenchDurationS, "duration_s", duration_s,
          "at most " + format_number(kMaxBenchDurationS) +
              " s (every trace keeps t, f and z2 of each run in memory)");
  require(recorded_duration_s <= kMaxBenchDurationS, "signals.recorded_duration_s",
          recorded_duration_s, "at most " + format_number(kMaxBenchDurationS) + " s");
  require(closed_loop_duration_s <= kMaxBenchClosedLoopS, "closed_loop_duration_s",
          closed_loop_duration_s,
          "at most " + format_number(kMaxBenchClosedLoopS) + " s (three closed-loop runs)");
  for (int i = 0; i < 2; ++i) {
    require(map_points[i] <= kMaxBenchMapPoints, "map.points", map_points[i],
            "at most " + std::to_string(kMaxBenchMapPoints) + " per axis of the map");
  }
  const double steps = total_estimator_steps();
  require(steps <= kMaxBenchEstimatorSteps, "the configuration's size",
          format_significant(steps, 3) + " estimator updates",
          "at most " + format_significant(kMaxBenchEstimatorSteps, 3) +
              " estimator updates in total (cases x duration_s / T: about a minute at 12 ns an "
              "update on 2 cores); reduce duration_s, the sweeps, the noise levels or map.points");
}

double EstimatorBenchOptions::total_estimator_steps() const {
  double variants = 0.0;
  for (auto k : estimators) variants += is_nonlinear(k) ? 1.0 : double(omega0_matches.size());
  const double signals = 3.0 + double(sine_frequencies_hz.size()) + (recorded ? 1.0 : 0.0);
  const double periods = double(sample_periods_s.size());
  const double cases = variants * periods *
                       (signals * double(gain_scales.size()) * double(delta1_values.size()) *
                            double(noise_std.size()) +
                        double(map_points[0]) * double(map_points[1]) + 3.0);
  double shortest_period = sample_periods_s.empty() ? 1.0 : sample_periods_s[0];
  for (double t : sample_periods_s) shortest_period = std::min(shortest_period, t);
  return cases * std::max(duration_s, recorded_duration_s) / shortest_period;
}

EstimatorBenchOptions quick_options(EstimatorBenchOptions o) {
  o.duration_s = 0.3;
  o.gain_scales = {0.5, 1.0, 2.0};
  o.delta1_values = {0.003, 0.01};
  o.sine_frequencies_hz = {10.0};
  o.noise_std = {0.0, 0.02};
  o.recorded_duration_s = 1.0;
  o.map_points = {5, 4};
  o.closed_loop_duration_s = 3.0;
  return o;
}

// ---------------------------------------------------------------------------------- the run

namespace {

std::vector<EstimatorVariant> make_variants(const EstimatorBenchOptions& o) {
  std::vector<EstimatorVariant> variants;
  for (auto kind : o.estimators) {
    if (is_nonlinear(kind)) {
      variants.push_back({kind, Omega0Match::kBeta1, to_string(kind)});
    } else {
      for (auto m : o.omega0_matches)
        variants.push_back({kind, m, to_string(kind) + "@" + to_string(m)});
    }
  }
  return variants;
}

/// The wrapper fed the simulator's (y, u) must reproduce its z2 bit for bit.
ReplayCheck replay_check(const ClosedLoopSetup& sim, const Recording& rec, int axis) {
  EstimatorOptions eo;
  eo.kind = EstimatorKind::kNonlinearEuler;
  eo.nonlinear = sim.adrc[axis].eso;
  eo.sample_period_s = sim.sample_period_s;
  auto est = make_estimator(eo);
  est->reset(0.0, 0.0);
  ReplayCheck replay;
  replay.axis = axis_name(axis);
  replay.samples = static_cast<long>(rec.y.size());
  for (std::size_t k = 0; k < rec.y.size(); ++k) {
    const double d = est->z2() - rec.z2[k];
    replay.max_abs_z2_difference =
        std::max(replay.max_abs_z2_difference,
                 std::isnan(d) ? std::numeric_limits<double>::infinity() : std::abs(d));
    est->update(rec.y[k], rec.u[k]);
  }
  replay.bit_identical = replay.max_abs_z2_difference == 0.0;
  return replay;
}

/// The paper's gains in the closed loop of `sc` for at most `duration_s`.
ClosedLoopCheck closed_loop_check(const std::string& name, ClosedLoopSetup sc, double duration_s,
                                  int axis) {
  sc.duration_s = std::min(sc.duration_s, duration_s);
  const Recording r = record_closed_loop(sc, sc.duration_s, axis);
  ClosedLoopCheck c;
  c.scenario = name;
  c.sample_period_s = sc.sample_period_s;
  c.duration_s = sc.duration_s;
  c.diverged = r.result.diverged;
  c.diverged_at_s = r.result.diverged_at_s;
  c.reason = r.result.diverged_reason;
  for (std::size_t k = 0; k < r.f.size(); ++k) {
    const double e = std::abs(r.z2[k] - r.f[k]);
    c.max_abs_z2_minus_f = std::isfinite(e) ? std::max(c.max_abs_z2_minus_f, e)
                                            : std::numeric_limits<double>::infinity();
  }
  return c;
}

std::vector<SignalSpec> make_signals(const EstimatorBenchOptions& o, const Recording& rec,
                                     double recorded_period_s) {
  auto base = [&](SignalKind k, const std::string& name) {
    SignalSpec s;
    s.kind = k;
    s.name = name;
    s.duration_s = o.duration_s;
    s.amplitude = o.amplitude;
    s.slope = o.ramp_slope;
    s.chirp_start_hz = o.chirp_start_hz;
    s.chirp_end_hz = o.chirp_end_hz;
    return s;
  };
  std::vector<SignalSpec> signals;
  signals.push_back(base(SignalKind::kStep, "step"));
  signals.push_back(base(SignalKind::kRamp, "ramp"));
  for (double fr : o.sine_frequencies_hz) {
    auto s = base(SignalKind::kSine, "sine-" + format_significant(fr, 3) + "Hz");
    s.frequency_hz = fr;
    signals.push_back(s);
  }
  signals.push_back(base(SignalKind::kChirp, "chirp"));
  if (o.recorded) {
    auto s = base(SignalKind::kRecorded, std::string("recorded-") + axis_name(o.recorded_axis));
    s.duration_s = o.recorded_duration_s;
    // The samples that cover recorded_duration_s (and one beyond for interpolation).
    const std::size_t n = std::min(
        rec.f.size(),
        static_cast<std::size_t>(std::floor(o.recorded_duration_s / recorded_period_s)) + 2);
    s.recorded.assign(rec.f.begin(), rec.f.begin() + static_cast<long>(n));
    s.recorded_period_s = recorded_period_s;
    signals.push_back(s);
  }
  return signals;
}

/// The three kinds of jobs, one index space: the sweep (variant, signal, period, gain, δ1;
/// every noise level inside one job), the convergence map (variant, period, δ1, gain) and the
/// stability rows (axis, period, variant).
struct CaseGrid {
  int nv, ns, np, ng, nd, nn, map_gains, map_deltas;
  int sweep() const { return nv * ns * np * ng * nd; }
  int map() const { return nv * np * map_gains * map_deltas; }
  int stability() const { return 3 * np * nv; }
  int total() const { return sweep() + map() + stability(); }
};

struct SweepIndex {
  int v, s, p, g, d;
};
SweepIndex sweep_index(const CaseGrid& c, int i) {
  SweepIndex x{};
  x.d = i % c.nd;
  i /= c.nd;
  x.g = i % c.ng;
  i /= c.ng;
  x.p = i % c.np;
  i /= c.np;
  x.s = i % c.ns;
  x.v = i / c.ns;
  return x;
}

/// What the jobs share (read-only) and where they write (each its own slots).
struct BenchWork {
  const EstimatorBenchOptions& o;
  const EstimatorBenchResult& res;
  CaseGrid grid;
  std::vector<SignalSeries> series;  ///< [signal * np + period]
  std::vector<double> normal;        ///< the common noise sequence n[k]
  std::vector<double> map_g, map_d;
  int default_scale = 0, default_delta = 0;
  // Outputs
  std::vector<BenchRecord> records;  ///< [sweep case * nn + noise level]
  std::vector<char> record_ran;      ///< 1 when the sweep case ran (not skipped)
  std::vector<Trace> traces;         ///< [(v * ns + s) * np + p]
  std::vector<int> map_status;
  std::vector<double> map_rho;
  std::vector<StabilityRow> stability;

  const SignalSeries& ser(int s, int p) const { return series[std::size_t(s * grid.np + p)]; }
};

void run_sweep_case(BenchWork& w, int i) {
  const auto& o = w.o;
  const SweepIndex x = sweep_index(w.grid, i);
  const EstimatorVariant& variant = w.res.variants[std::size_t(x.v)];
  // δ1 does not enter a linear ESO matched on β1: only its default δ1 is run.
  if (!is_nonlinear(variant.kind) && variant.match == Omega0Match::kBeta1 && x.d != w.default_delta)
    return;
  const auto& ser = w.ser(x.s, x.p);
  const EstimatorOptions eo = variant_options(variant, o.nominal, o.gain_scales[x.g],
                                              o.delta1_values[x.d], o.sample_periods_s[x.p]);
  const auto stab = linearised_error_map(eo);
  const std::vector<double> clean = run_estimator(eo, ser, w.normal, 0.0);
  const int nn = w.grid.nn;
  for (int k = 0; k < nn; ++k) {
    BenchRecord& br = w.records[static_cast<std::size_t>(i * nn + k)];
    br.variant = x.v;
    br.signal = x.s;
    br.period = x.p;
    br.gain_scale = o.gain_scales[x.g];
    br.delta1 = o.delta1_values[x.d];
    br.noise_std = o.noise_std[k];
    if (is_nonlinear(eo.kind)) {
      br.beta1 = eo.nonlinear.beta1;
      br.beta2 = eo.nonlinear.beta2;
    } else {
      br.beta1 = eo.linear.beta1();
      br.beta2 = eo.linear.beta2();
      br.omega0 = eo.linear.omega0_rad_s;
    }
    br.spectral_radius = stab.defined ? stab.spectral_radius : EstimateMetrics::kNull;
    if (o.noise_std[k] == 0.0) {
      br.metrics = compute_metrics(ser.t, ser.f, clean, o.metrics);
    } else {
      const auto noisy = run_estimator(eo, ser, w.normal, o.noise_std[k]);
      std::vector<double> noise(ser.t.size());
      for (std::size_t j = 0; j < noise.size(); ++j) noise[j] = o.noise_std[k] * w.normal[j];
      br.metrics = compute_metrics(ser.t, ser.f, noisy, o.metrics, &clean, &noise);
    }
  }
  w.record_ran[std::size_t(i)] = 1;
  if (x.g == w.default_scale && x.d == w.default_delta) {
    Trace& tr = w.traces[static_cast<std::size_t>((x.v * w.grid.ns + x.s) * w.grid.np + x.p)];
    tr.variant = x.v;
    tr.signal = x.s;
    tr.period = x.p;
    tr.t = ser.t;
    tr.f = ser.f;
    tr.z2 = clean;
  }
}

/// The step signal is the first of make_signals().
constexpr int kStepSignal = 0;

void run_map_case(BenchWork& w, int i) {
  int r = i;
  const int gi = r % w.grid.map_gains;
  r /= w.grid.map_gains;
  const int di = r % w.grid.map_deltas;
  r /= w.grid.map_deltas;
  const int p = r % w.grid.np;
  const int v = r / w.grid.np;
  const EstimatorOptions eo =
      variant_options(w.res.variants[std::size_t(v)], w.o.nominal, w.map_g[std::size_t(gi)],
                      w.map_d[std::size_t(di)], w.o.sample_periods_s[p]);
  const auto& ser = w.ser(kStepSignal, p);
  const auto m = compute_metrics(ser.t, ser.f, run_estimator(eo, ser, w.normal, 0.0), w.o.metrics);
  w.map_status[std::size_t(i)] = m.diverged ? 0 : (std::isfinite(m.convergence_time_abs_s) ? 2 : 1);
  const auto stab = linearised_error_map(eo);
  w.map_rho[std::size_t(i)] = stab.defined ? stab.spectral_radius : EstimateMetrics::kNull;
}

void run_stability_case(BenchWork& w, int i) {
  static const std::array<const char*, 3> kAxes{"roll", "pitch", "yaw"};
  const int v = i % w.grid.nv;
  const int p = (i / w.grid.nv) % w.grid.np;
  const int a = i / (w.grid.nv * w.grid.np);
  EsoGains g = table2_adrc_params()[std::size_t(a)].eso;
  g.alpha = w.o.nominal.alpha;
  g.delta1 = w.o.nominal.delta1;
  StabilityRow& row = w.stability[std::size_t(i)];
  row.axis = kAxes[std::size_t(a)];
  row.sample_period_s = w.o.sample_periods_s[p];
  row.variant = v;
  row.options =
      variant_options(w.res.variants[std::size_t(v)], g, 1.0, g.delta1, w.o.sample_periods_s[p]);
  row.stability = linearised_error_map(row.options);
  const auto& ser = w.ser(kStepSignal, p);
  const auto z2 = run_estimator(row.options, ser, w.normal, 0.0);
  const auto m = compute_metrics(ser.t, ser.f, z2, w.o.metrics);
  row.simulated_diverged = m.diverged;
  row.simulated_converged = std::isfinite(m.convergence_time_abs_s);
  row.simulated_final_abs_error = std::abs(z2.back() - ser.f.back());
  row.agrees = row.stability.defined && (row.stability.stable == !row.simulated_diverged);
}

std::vector<ConvergenceMap> assemble_maps(const BenchWork& w) {
  std::vector<ConvergenceMap> maps;
  const CaseGrid& c = w.grid;
  for (int v = 0; v < c.nv; ++v) {
    for (int p = 0; p < c.np; ++p) {
      ConvergenceMap cm;
      cm.variant = v;
      cm.period = p;
      cm.gain_scales = w.map_g;
      cm.delta1_values = w.map_d;
      cm.status.assign(std::size_t(c.map_deltas), std::vector<int>(std::size_t(c.map_gains)));
      cm.spectral_radius.assign(std::size_t(c.map_deltas),
                                std::vector<double>(std::size_t(c.map_gains)));
      for (int di = 0; di < c.map_deltas; ++di) {
        for (int gi = 0; gi < c.map_gains; ++gi) {
          const auto idx = std::size_t(((v * c.np + p) * c.map_deltas + di) * c.map_gains + gi);
          cm.status[std::size_t(di)][std::size_t(gi)] = w.map_status[idx];
          cm.spectral_radius[std::size_t(di)][std::size_t(gi)] = w.map_rho[idx];
        }
      }
      maps.push_back(std::move(cm));
    }
  }
  return maps;
}

/// The verdict on the paper's ESO with Table 2 gains and the findings sentences.
void judge_and_describe(EstimatorBenchResult& res) {
  const auto& o = res.options;
  res.paper_eso_stable_at_all_periods = true;
  for (const auto& row : res.stability) {
    if (res.variants[std::size_t(row.variant)].kind != EstimatorKind::kNonlinearEuler) continue;
    const bool ok = row.stability.defined && row.stability.stable && !row.simulated_diverged;
    if (!ok) res.paper_eso_stable_at_all_periods = false;
    std::ostringstream os;
    os << "Paper's ESO (16)-(17), forward Euler, Table 2 " << row.axis
       << " gains (beta1 = " << fmt(row.options.nonlinear.beta1, 4)
       << ", beta2 = " << fmt(row.options.nonlinear.beta2, 4)
       << ", delta1 = " << fmt(row.options.nonlinear.delta1)
       << ") at T = " << fmt(row.sample_period_s * 1e3)
       << " ms: linear-region error map has eigenvalues "
       << fmt(row.stability.eigenvalues[0].real(), 4)
       << (row.stability.eigenvalues[0].imag() != 0.0
               ? "±" + fmt(std::abs(row.stability.eigenvalues[0].imag()), 4) + "i"
               : "")
       << " and " << fmt(row.stability.eigenvalues[1].real(), 4) << ", spectral radius "
       << fmt(row.stability.spectral_radius, 4) << " -> "
       << (row.stability.stable ? "stable" : "UNSTABLE") << "; simulated on a " << fmt(o.amplitude)
       << " rad/s^2 step: "
       << (row.simulated_diverged
               ? "diverges"
               : (row.simulated_converged ? "converges" : "bounded, not converged"))
       << (row.agrees ? " (agrees)." : " (DISAGREES with the prediction).");
    res.findings.push_back(os.str());
  }
  {
    Judgement& j = res.paper_eso_stability;
    const StabilityRow* worst = nullptr;
    bool defined = true;
    for (const auto& row : res.stability) {
      if (res.variants[row.variant].kind != EstimatorKind::kNonlinearEuler) continue;
      defined = defined && row.stability.defined;
      if (worst == nullptr || row.stability.spectral_radius > worst->stability.spectral_radius)
        worst = &row;
    }
    if (worst == nullptr || !defined) {
      j = not_judged("the linear-region error map of the paper's ESO is undefined");
    } else {
      j = judge_below(worst->stability.spectral_radius, 1.0,
                      "spectral radius 1 of the linear-region error map (forward Euler)");
      if (!res.paper_eso_stable_at_all_periods) j.verdict = Verdict::kViolated;
      Counterexample x;
      x.state = {{"sample_period_s", worst->sample_period_s},
                 {"beta1", worst->options.nonlinear.beta1},
                 {"beta2", worst->options.nonlinear.beta2}};
      x.value = worst->stability.spectral_radius;
      j.counterexample = x;
    }
  }
  for (const auto& c : res.closed_loop) {
    std::ostringstream os;
    os << "Closed loop " << c.scenario << " (T = " << fmt(c.sample_period_s * 1e3) << " ms, "
       << fmt(c.duration_s) << " s): "
       << (c.diverged ? "DIVERGES at t = " + fmt(c.diverged_at_s, 4) + " s (" + c.reason + ")"
                      : "does not diverge")
       << "; max |z2 - f| on " << axis_name(o.recorded_axis) << " = " << fmt(c.max_abs_z2_minus_f)
       << " rad/s^2.";
    res.findings.push_back(os.str());
  }
}

}  // namespace

EstimatorBenchResult run_estimator_bench(const EstimatorBenchOptions& options) {
  options.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  EstimatorBenchResult res;
  res.options = options;
  const auto& o = options;
  res.variants = make_variants(o);

  // Closed-loop recording (the recorded signal and the replay check) and closed-loop checks.
  const ClosedLoopSetup sim = paper_sim_setup();
  const Recording rec = record_closed_loop(
      sim, std::max(o.recorded_duration_s, o.closed_loop_duration_s), o.recorded_axis);
  res.replay = replay_check(sim, rec, o.recorded_axis);
  res.closed_loop.push_back(
      closed_loop_check("paper-sim", sim, o.closed_loop_duration_s, o.recorded_axis));
  ClosedLoopSetup sim2 = sim;
  sim2.sample_period_s = paper_experiment_setup().sample_period_s;  // §5.1 flight at §5.2's T
  res.closed_loop.push_back(
      closed_loop_check("paper-sim at T = 2 ms", sim2, o.closed_loop_duration_s, o.recorded_axis));
  res.closed_loop.push_back(closed_loop_check("paper-experiment", paper_experiment_setup(),
                                              o.closed_loop_duration_s, o.recorded_axis));
  res.signals = make_signals(o, rec, sim.sample_period_s);

  BenchWork w{o, res, {}, {}, {}, {}, {}, 0, 0, {}, {}, {}, {}, {}, {}};
  w.grid = {static_cast<int>(res.variants.size()),
            static_cast<int>(res.signals.size()),
            static_cast<int>(o.sample_periods_s.size()),
            static_cast<int>(o.gain_scales.size()),
            static_cast<int>(o.delta1_values.size()),
            static_cast<int>(o.noise_std.size()),
            o.map_points[0],
            o.map_points[1]};
  const CaseGrid& grid = w.grid;
  w.default_scale = closest_log(o.gain_scales, 1.0);
  w.default_delta = closest_log(o.delta1_values, o.nominal.delta1);
  w.series.resize(static_cast<std::size_t>(grid.ns * grid.np));
  std::size_t longest = 0;
  for (int s = 0; s < grid.ns; ++s) {
    for (int p = 0; p < grid.np; ++p) {
      auto& ser = w.series[std::size_t(s * grid.np + p)];
      ser = make_series(res.signals[std::size_t(s)], o.sample_periods_s[p], o.nominal.b0, o.drive);
      longest = std::max(longest, ser.t.size());
    }
  }
  w.normal = standard_normal_sequence(o.seed, longest);
  w.map_g = geometric(o.map_gain_range[0], o.map_gain_range[1], grid.map_gains);
  w.map_d = geometric(o.map_delta1_range[0], o.map_delta1_range[1], grid.map_deltas);
  w.records.resize(static_cast<std::size_t>(grid.sweep() * grid.nn));
  w.record_ran.assign(static_cast<std::size_t>(grid.sweep()), 0);
  w.traces.resize(static_cast<std::size_t>(grid.nv * grid.ns * grid.np));
  w.map_status.resize(static_cast<std::size_t>(grid.map()));
  w.map_rho.resize(static_cast<std::size_t>(grid.map()));
  w.stability.resize(static_cast<std::size_t>(grid.stability()));

  ParallelOptions po;
  po.threads = o.threads;
  po.stop_requested = [] { return interrupt_requested(); };
  if (o.progress)
    po.progress = [&o](long done, long count) { o.progress(double(done) / double(count)); };
  parallel_for(
      grid.total(),
      [&w, &grid](long j) {
        const int i = static_cast<int>(j);
        if (i < grid.sweep())
          run_sweep_case(w, i);
        else if (i < grid.sweep() + grid.map())
          run_map_case(w, i - grid.sweep());
        else
          run_stability_case(w, i - grid.sweep() - grid.map());
      },
      po);
  throw_if_interrupted();

  for (auto& t : w.traces) {
    if (!t.t.empty()) res.traces.push_back(std::move(t));
  }
  for (std::size_t i = 0; i < w.record_ran.size(); ++i) {
    if (!w.record_ran[i]) continue;  // a skipped case (see run_sweep_case)
    for (int k = 0; k < grid.nn; ++k)
      res.records.push_back(w.records[i * std::size_t(grid.nn) + k]);
  }
  res.maps = assemble_maps(w);
  res.stability = std::move(w.stability);
  judge_and_describe(res);
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace qc
