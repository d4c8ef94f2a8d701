// SPDX-License-Identifier: MIT
#include "quadcert/report/estimator_bench_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "quadcert/control/attitude.h"
#include "quadcert/core/format.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gnuplot.h"
#include "quadcert/report/verdict_json.h"

namespace qc {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Fraction of the f range added above and below it in the z2-against-f plots, so that a
/// divergent estimate leaves the frame instead of flattening the true f.
constexpr double kPlotRangePad = 0.5;

/// Significant digits in the Markdown tables and titles (%g style: 1400, 2.9e+04).
constexpr int kTableDigits = 3;
/// Significant digits of the numbers in the plots' inline data.
constexpr int kDataDigits = 9;

/// A table cell: an undefined value (NaN, infinite) is "—".
std::string num(double v, int precision = kTableDigits) {
  if (!std::isfinite(v)) return "—";
  return format_significant(v, precision);
}

/// Inline plot data: NaN for what gnuplot must skip.
std::string data_num(double v) {
  if (!std::isfinite(v)) return "NaN";
  return format_significant(v, kDataDigits);
}

std::string ms(double t) { return num(t * 1e3) + " ms"; }

json complex_json(const std::complex<double>& c) { return json::array({c.real(), c.imag()}); }

json metrics_json(const EstimateMetrics& m) {
  return {{"amplitude", m.amplitude},
          {"convergence_time_abs_s", m.convergence_time_abs_s},
          {"convergence_time_rel_s", m.convergence_time_rel_s},
          {"peak_error", m.peak_error},
          {"peak_ratio", m.peak_ratio},
          {"steady_rms_error", m.steady_rms_error},
          {"noise_gain", m.noise_gain},
          {"diverged", m.diverged},
          {"diverged_at_s", m.diverged_at_s}};
}

json options_json(const EstimatorBenchOptions& o) {
  json est = json::array();
  for (auto k : o.estimators) est.push_back(to_string(k));
  json match = json::array();
  for (auto m : o.omega0_matches) match.push_back(to_string(m));
  return {{"duration_s", o.duration_s},
          {"sample_periods_s", o.sample_periods_s},
          {"seed", o.seed},
          {"threads", o.threads},
          {"estimators", est},
          {"omega0_match", match},
          {"drive", to_string(o.drive)},
          {"closed_loop_duration_s", o.closed_loop_duration_s},
          {"gains",
           {{"beta1", o.nominal.beta1},
            {"beta2", o.nominal.beta2},
            {"b0", o.nominal.b0},
            {"alpha", o.nominal.alpha},
            {"delta1", o.nominal.delta1},
            {"scales", o.gain_scales},
            {"delta1_values", o.delta1_values}}},
          {"map",
           {{"gain_range", o.map_gain_range},
            {"delta1_range", o.map_delta1_range},
            {"points", o.map_points}}},
          {"signals",
           {{"amplitude", o.amplitude},
            {"ramp_slope", o.ramp_slope},
            {"sine_frequencies_hz", o.sine_frequencies_hz},
            {"chirp_start_hz", o.chirp_start_hz},
            {"chirp_end_hz", o.chirp_end_hz},
            {"recorded", o.recorded},
            {"recorded_axis", axis_name(o.recorded_axis)},
            {"recorded_duration_s", o.recorded_duration_s},
            {"noise_std", o.noise_std}}},
          {"metrics",
           {{"band_abs", o.metrics.band_abs},
            {"band_rel", o.metrics.band_rel},
            {"settle_window_s", o.metrics.settle_window_s},
            {"steady_fraction", o.metrics.steady_fraction},
            {"divergence_growth", o.metrics.divergence_growth},
            {"divergence_factor", o.metrics.divergence_factor},
            {"divergence_floor", o.metrics.divergence_floor}}}};
}

const BenchRecord* find_record(const EstimatorBenchResult& r, int v, int s, int p, double scale,
                               double delta1, double noise) {
  for (const auto& rec : r.records) {
    if (rec.variant == v && rec.signal == s && rec.period == p && rec.gain_scale == scale &&
        rec.delta1 == delta1 && rec.noise_std == noise)
      return &rec;
  }
  return nullptr;
}

double default_scale(const EstimatorBenchOptions& o) {
  double best = o.gain_scales[0];
  for (double s : o.gain_scales)
    if (std::abs(std::log(s)) < std::abs(std::log(best))) best = s;
  return best;
}

double default_delta1(const EstimatorBenchOptions& o) {
  double best = o.delta1_values[0];
  for (double d : o.delta1_values)
    if (std::abs(std::log(d / o.nominal.delta1)) < std::abs(std::log(best / o.nominal.delta1)))
      best = d;
  return best;
}

std::string eig_text(const DiscreteStability& s) {
  if (!s.defined) return "—";
  std::ostringstream os;
  for (int i = 0; i < 2; ++i) {
    if (i) os << ", ";
    os << num(s.eigenvalues[i].real(), 4);
    if (s.eigenvalues[i].imag() != 0.0) {
      os << (s.eigenvalues[i].imag() > 0 ? "+" : "−") << num(std::abs(s.eigenvalues[i].imag()), 4)
         << "i";
    }
  }
  return os.str();
}

}  // namespace

json bench_to_json(const EstimatorBenchResult& r) {
  json j = bench_to_json_without_records(r);
  j["records"] = bench_records_json(r);
  return j;
}

json bench_records_json(const EstimatorBenchResult& r) {
  json recs = json::array();
  for (const auto& b : r.records) {
    json rj = {{"estimator", r.variants[b.variant].label},
               {"signal", r.signals[b.signal].name},
               {"sample_period_s", r.options.sample_periods_s[b.period]},
               {"gain_scale", b.gain_scale},
               {"delta1", b.delta1},
               {"noise_std", b.noise_std},
               {"beta1", b.beta1},
               {"beta2", b.beta2},
               {"omega0", b.omega0},
               {"spectral_radius", b.spectral_radius}};
    rj.update(metrics_json(b.metrics));
    recs.push_back(rj);
  }
  return recs;
}

json bench_to_json_without_records(const EstimatorBenchResult& r) {
  json j;
  j["tool"] = "quadcert estimator-bench";
  j["version"] = QUADCERT_VERSION;
  j["config"] = options_json(r.options);
  j["seed"] = r.options.seed;
  j["definitions"] = {
      {"error", "e[k] = z2[k] - f(kT), z2[k] the estimate held at sample k (before update k)"},
      {"convergence_time_abs_s",
       "first t[k*] after which |e| <= metrics.band_abs for every later sample, with at least "
       "metrics.settle_window_s inside the band at the end of the run; null if never"},
      {"convergence_time_rel_s", "as convergence_time_abs_s with band metrics.band_rel * max|f|"},
      {"peak_error", "max |e| before convergence_time_abs_s (whole run if not converged)"},
      {"peak_ratio", "peak_error / |e[0]|"},
      {"steady_rms_error", "RMS of e over the last metrics.steady_fraction of the samples"},
      {"noise_gain",
       "RMS(z2 with noise - z2 without noise) / RMS(measurement noise) over the steady window "
       "[1/s]; null without noise"},
      {"diverged",
       "non-finite z2, or max|e| over the last quarter > divergence_growth x max|e| over the "
       "quarter before AND > divergence_factor x max(max|f|, divergence_floor)"},
      {"gain_scale",
       "kappa: nonlinear beta1 = kappa*beta1*, beta2 = kappa^2*beta2*; linear omega0 = "
       "kappa*omega0*"},
      {"omega0_match",
       "beta1: omega0* = beta1*/2; beta2-linear: omega0* = sqrt(beta2* delta1^(alpha-1))"},
      {"spectral_radius",
       "of the linearised discrete error map (|e1| <= delta1 for the nonlinear ESO)"},
      {"map_status", "0 diverged, 1 bounded but not converged, 2 converged (step, no noise)"}};
  json variants = json::array();
  for (const auto& v : r.variants) {
    variants.push_back(
        {{"label", v.label},
         {"kind", to_string(v.kind)},
         {"omega0_match", is_nonlinear(v.kind) ? json(nullptr) : json(to_string(v.match))}});
  }
  j["estimators"] = variants;
  json signals = json::array();
  for (const auto& s : r.signals) {
    json sj = {{"name", s.name}, {"kind", to_string(s.kind)}, {"duration_s", s.duration_s}};
    if (s.kind == SignalKind::kStep || s.kind == SignalKind::kSine || s.kind == SignalKind::kChirp)
      sj["amplitude"] = s.amplitude;
    if (s.kind == SignalKind::kRamp) sj["slope"] = s.slope;
    if (s.kind == SignalKind::kSine) sj["frequency_hz"] = s.frequency_hz;
    if (s.kind == SignalKind::kChirp) {
      sj["start_hz"] = s.chirp_start_hz;
      sj["end_hz"] = s.chirp_end_hz;
    }
    if (s.kind == SignalKind::kRecorded) {
      sj["source"] = "qc::simulate(qc::paper_sim_scenario()), true f of the " +
                     std::string(axis_name(r.options.recorded_axis)) +
                     " axis, linearly interpolated between its samples";
      sj["recorded_period_s"] = s.recorded_period_s;
    }
    signals.push_back(sj);
  }
  j["signals"] = signals;
  json stab = json::array();
  for (const auto& row : r.stability) {
    const auto& s = row.stability;
    json eig = json::array();
    json ceig = json::array();
    for (int i = 0; i < 2; ++i) {
      eig.push_back(complex_json(s.eigenvalues[i]));
      ceig.push_back(complex_json(s.continuous_eigenvalues[i]));
    }
    const bool nl = is_nonlinear(row.options.kind);
    stab.push_back({{"axis", row.axis},
                    {"sample_period_s", row.sample_period_s},
                    {"estimator", r.variants[row.variant].label},
                    {"beta1", nl ? row.options.nonlinear.beta1 : row.options.linear.beta1()},
                    {"beta2", nl ? row.options.nonlinear.beta2 : row.options.linear.beta2()},
                    {"delta1", nl ? json(row.options.nonlinear.delta1) : json(nullptr)},
                    {"omega0", nl ? json(nullptr) : json(row.options.linear.omega0_rad_s)},
                    {"defined", s.defined},
                    {"k2_effective", s.k2_effective},
                    {"map", s.map},
                    {"eigenvalues", eig},
                    {"continuous_eigenvalues", ceig},
                    {"spectral_radius", s.defined ? json(s.spectral_radius) : json(nullptr)},
                    {"predicted_stable", s.stable},
                    {"simulated_diverged", row.simulated_diverged},
                    {"simulated_converged", row.simulated_converged},
                    {"simulated_final_abs_error", row.simulated_final_abs_error},
                    {"agrees", row.agrees}});
  }
  j["stability"] = stab;
  json cl = json::array();
  for (const auto& c : r.closed_loop) {
    cl.push_back({{"scenario", c.scenario},
                  {"sample_period_s", c.sample_period_s},
                  {"duration_s", c.duration_s},
                  {"diverged", c.diverged},
                  {"diverged_at_s", c.diverged_at_s},
                  {"reason", c.reason},
                  {"axis", axis_name(r.options.recorded_axis)},
                  {"max_abs_z2_minus_f", c.max_abs_z2_minus_f}});
  }
  j["closed_loop"] = cl;
  j["replay_check"] = {{"axis", r.replay.axis},
                       {"samples", r.replay.samples},
                       {"max_abs_z2_difference", r.replay.max_abs_z2_difference},
                       {"bit_identical", r.replay.bit_identical}};
  json maps = json::array();
  for (const auto& m : r.maps) {
    maps.push_back({{"estimator", r.variants[m.variant].label},
                    {"sample_period_s", r.options.sample_periods_s[m.period]},
                    {"gain_scales", m.gain_scales},
                    {"delta1_values", m.delta1_values},
                    {"status", m.status},
                    {"spectral_radius", m.spectral_radius}});
  }
  j["maps"] = maps;
  j["findings"] = r.findings;
  Json stability;
  add_judgement(stability, r.paper_eso_stability, "counterexample");
  j["verdict"] = {{"paper_eso_stable_at_all_periods", r.paper_eso_stable_at_all_periods},
                  {"paper_eso_stability", nlohmann::json::parse(stability.dump())}};
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

std::string bench_to_markdown(const EstimatorBenchResult& r) {
  const auto& o = r.options;
  const double ks = default_scale(o);
  const double kd = default_delta1(o);
  std::ostringstream md;
  md << "# Estimator benchmark\n\n"
     << "Generated by `quadcert estimator-bench` (see README.md beside this file for the "
        "definitions). Noise seed "
     << o.seed << ", plant drive `" << to_string(o.drive)
     << "`, nominal gains β1 = " << num(o.nominal.beta1, 5) << ", β2 = " << num(o.nominal.beta2, 5)
     << ", b0 = " << num(o.nominal.b0) << ", δ1 = " << num(o.nominal.delta1) << " (Table 2 roll). "
     << "Wall time " << num(r.wall_time_s) << " s.\n\n";
  md << "## Findings\n\n";
  md << "Verdict: the paper's ESO with Table 2 gains is "
     << (r.paper_eso_stable_at_all_periods ? "stable" : "**NOT stable**")
     << " at every configured sample period.\n\n";
  for (const auto& f : r.findings) md << "- " << f << "\n";
  md << "- Replay: qc::NonlinearEso behind the Estimator interface, fed the simulator's measured "
     << r.replay.axis << " rate and commanded torque over " << r.replay.samples
     << " samples, reproduces the simulator's z2 with max |difference| = "
     << num(r.replay.max_abs_z2_difference) << (r.replay.bit_identical ? " (bit-identical)" : "")
     << ".\n\n";

  md << "## Discrete stability of the linearised error map (Table 2 gains per axis)\n\n"
     << "| axis | T | estimator | β1 | k2 (linear region) [1/s²] | eigenvalues | ρ | predicted | "
        "simulated (step) | agrees |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : r.stability) {
    const bool nl = is_nonlinear(row.options.kind);
    md << "| " << row.axis << " | " << ms(row.sample_period_s) << " | "
       << r.variants[row.variant].label << " | "
       << num(nl ? row.options.nonlinear.beta1 : row.options.linear.beta1(), 4) << " | "
       << num(row.stability.k2_effective, 4) << " | " << eig_text(row.stability) << " | "
       << num(row.stability.spectral_radius, 4) << " | "
       << (row.stability.stable ? "stable" : "**unstable**") << " | "
       << (row.simulated_diverged ? "**diverges**"
                                  : (row.simulated_converged ? "converges" : "bounded"))
       << " | " << (row.agrees ? "yes" : "**no**") << " |\n";
  }
  md << "\n## Closed-loop runs of the simulator (Table 2 gains)\n\n"
     << "| scenario | T | duration | diverged | at [s] | max abs(z2 − f) "
     << axis_name(o.recorded_axis) << " |\n|---|---|---|---|---|---|\n";
  for (const auto& c : r.closed_loop) {
    md << "| " << c.scenario << " | " << ms(c.sample_period_s) << " | " << num(c.duration_s)
       << " s | " << (c.diverged ? "**yes**" : "no") << " | " << num(c.diverged_at_s, 4) << " | "
       << num(c.max_abs_z2_minus_f) << " |\n";
  }

  for (int p = 0; p < static_cast<int>(o.sample_periods_s.size()); ++p) {
    md << "\n## T = " << ms(o.sample_periods_s[p]) << ", default gains (κ = " << num(ks)
       << ", δ1 = " << num(kd) << "), no noise\n\n"
       << "Convergence times in s (— = not converged or diverged), errors in rad/s².\n\n"
       << "| signal | estimator | t_conv abs | t_conv rel | peak | peak ratio | steady RMS | "
          "diverged |\n|---|---|---|---|---|---|---|---|\n";
    for (int s = 0; s < static_cast<int>(r.signals.size()); ++s) {
      for (int v = 0; v < static_cast<int>(r.variants.size()); ++v) {
        const auto* b =
            find_record(r, v, s, p, ks, kd, o.noise_std[0] == 0.0 ? 0.0 : o.noise_std[0]);
        if (b == nullptr) continue;
        const auto& m = b->metrics;
        md << "| " << r.signals[s].name << " | " << r.variants[v].label << " | "
           << num(m.convergence_time_abs_s) << " | " << num(m.convergence_time_rel_s) << " | "
           << num(m.peak_error) << " | " << num(m.peak_ratio) << " | " << num(m.steady_rms_error)
           << " | " << (m.diverged ? "**yes**" : "no") << " |\n";
      }
    }
    md << "\n### Noise (step signal, default gains, T = " << ms(o.sample_periods_s[p]) << ")\n\n"
       << "Noise gain [1/s] = RMS of z2's noise-induced part / RMS of the measurement noise; "
          "steady RMS error in rad/s².\n\n| estimator |";
    for (double sg : o.noise_std)
      if (sg > 0.0) md << " gain σ=" << num(sg) << " | RMS err σ=" << num(sg) << " |";
    md << "\n|---|";
    for (double sg : o.noise_std)
      if (sg > 0.0) md << "---|---|";
    md << "\n";
    for (int v = 0; v < static_cast<int>(r.variants.size()); ++v) {
      md << "| " << r.variants[v].label << " |";
      for (double sg : o.noise_std) {
        if (sg <= 0.0) continue;
        const auto* b = find_record(r, v, 0, p, ks, kd, sg);
        md << " " << (b ? num(b->metrics.noise_gain) : "—") << " | "
           << (b ? num(b->metrics.steady_rms_error) : "—") << " |";
      }
      md << "\n";
    }
    md << "\n### Convergence time [s] against gain scale κ (step, δ1 = " << num(kd)
       << ", no noise; — = not converged, D = diverged)\n\n| estimator |";
    for (double g : o.gain_scales) md << " κ=" << num(g) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < o.gain_scales.size(); ++i) md << "---|";
    md << "\n";
    for (int v = 0; v < static_cast<int>(r.variants.size()); ++v) {
      md << "| " << r.variants[v].label << " |";
      for (double g : o.gain_scales) {
        const auto* b = find_record(r, v, 0, p, g, kd, o.noise_std[0]);
        md << " "
           << (b == nullptr ? "—"
                            : (b->metrics.diverged ? "D" : num(b->metrics.convergence_time_abs_s)))
           << " |";
      }
      md << "\n";
    }
  }
  md << "\n## Convergence maps (step, no noise): share of the (κ, δ1) grid\n\n"
     << "| estimator | T | converged | bounded | diverged | predicted stable (ρ < 1) |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& m : r.maps) {
    int counts[3] = {0, 0, 0};
    int stable = 0;
    int total = 0;
    for (std::size_t i = 0; i < m.status.size(); ++i) {
      for (std::size_t k = 0; k < m.status[i].size(); ++k) {
        ++counts[m.status[i][k]];
        ++total;
        if (m.spectral_radius[i][k] < 1.0) ++stable;
      }
    }
    md << "| " << r.variants[m.variant].label << " | " << ms(o.sample_periods_s[m.period]) << " | "
       << counts[2] << "/" << total << " | " << counts[1] << "/" << total << " | " << counts[0]
       << "/" << total << " | " << stable << "/" << total << " |\n";
  }
  md << "\nEvery record (all signals, gains, δ1, noise levels) is in estimators.json.\n";
  return md.str();
}

namespace {

const char* kPalette[] = {"#000000", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                          "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string colour(int i) { return kPalette[1 + i % 8]; }

std::string signal_plot(const EstimatorBenchResult& r, int s) {
  const auto& o = r.options;
  const int np = static_cast<int>(o.sample_periods_s.size());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100," << 380 * np << " noenhanced\nset output @OUTPUT@\n"
     << "set multiplot layout " << np << ",1\nset grid\nset key outside right\n"
     << "set xlabel 't [s]'\nset ylabel 'f, z2 [rad/s^2]'\n";
  for (int p = 0; p < np; ++p) {
    std::vector<const Trace*> tr;
    for (const auto& t : r.traces)
      if (t.signal == s && t.period == p) tr.push_back(&t);
    if (tr.empty()) continue;
    double lo = *std::min_element(tr[0]->f.begin(), tr[0]->f.end());
    double hi = *std::max_element(tr[0]->f.begin(), tr[0]->f.end());
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
    const double pad = kPlotRangePad * std::max(hi - lo, 1e-6);
    gp << "$d" << p << " << EOD\n";
    for (std::size_t k = 0; k < tr[0]->t.size(); ++k) {
      gp << data_num(tr[0]->t[k]) << " " << data_num(tr[0]->f[k]);
      for (const auto* t : tr) gp << " " << data_num(t->z2[k]);
      gp << "\n";
    }
    gp << "EOD\nset title '" << r.signals[s].name << ", T = " << ms(o.sample_periods_s[p])
       << ", default gains, no noise'\n"
       << (r.signals[s].kind == SignalKind::kStep ? "set xrange [0:0.1]\n" : "set xrange [*:*]\n")
       << "set yrange [" << lo - pad << ":" << hi + pad << "]\n"
       << "plot $d" << p << " using 1:2 with lines lw 3 lc rgb '#000000' title 'true f'";
    for (std::size_t i = 0; i < tr.size(); ++i) {
      gp << ", $d" << p << " using 1:" << i + 3 << " with lines lw 1.5 lc rgb '"
         << colour(tr[i]->variant) << "' title '" << r.variants[tr[i]->variant].label << "'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

std::string sweep_plot(const EstimatorBenchResult& r, bool noise) {
  const auto& o = r.options;
  const int np = static_cast<int>(o.sample_periods_s.size());
  const double kd = default_delta1(o);
  const double sigma = *std::max_element(o.noise_std.begin(), o.noise_std.end());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000," << 380 * np << " noenhanced\nset output @OUTPUT@\n"
     << "set multiplot layout " << np << ",1\nset grid\nset key outside right\nset logscale xy\n"
     << "set xlabel 'gain scale kappa (beta1 = kappa*beta1*, beta2 = kappa^2*beta2*; omega0 = "
        "kappa*omega0*)'\nset ylabel '"
     << (noise ? "noise gain [1/s]" : "convergence time (abs band) [s]") << "'\n";
  for (int p = 0; p < np; ++p) {
    gp << "$d" << p << " << EOD\n";
    for (double g : o.gain_scales) {
      gp << data_num(g);
      for (int v = 0; v < static_cast<int>(r.variants.size()); ++v) {
        const auto* b = find_record(r, v, 0, p, g, kd, noise ? sigma : o.noise_std[0]);
        double y = EstimateMetrics::kNull;
        if (b != nullptr) y = noise ? b->metrics.noise_gain : b->metrics.convergence_time_abs_s;
        gp << " " << data_num(y);
      }
      gp << "\n";
    }
    gp << "EOD\nset title 'step, T = " << ms(o.sample_periods_s[p]) << ", delta1 = " << num(kd)
       << (noise ? ", noise sigma = " + num(sigma) + " rad/s" : ", no noise")
       << " (missing point = not converged or diverged)'\nplot ";
    for (int v = 0; v < static_cast<int>(r.variants.size()); ++v) {
      gp << (v ? ", " : "") << "$d" << p << " using 1:" << v + 2
         << " with linespoints lw 1.5 pt 7 lc rgb '" << colour(v) << "' title '"
         << r.variants[v].label << "'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

std::string estimator_bench_map_script(const EstimatorBenchResult& r, int p) {
  const auto& o = r.options;
  std::vector<const ConvergenceMap*> maps;
  for (const auto& m : r.maps)
    if (m.period == p) maps.push_back(&m);
  const int n = static_cast<int>(maps.size());
  const int cols = std::max(1, std::min(3, n));
  const int rows = (n + cols - 1) / cols;
  // The reference point: kappa = 1 (each estimator's default gains, around Table 2 roll) at
  // the nominal delta1; the title states it and every value the map holds fixed.
  const std::string ref_kappa = "1", ref_delta1 = data_num(o.nominal.delta1);
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 420 * cols << "," << 360 * rows + 80
     << " noenhanced\nset output @OUTPUT@\n"
     << "set multiplot layout " << rows << "," << cols
     << " title \"T = " << ms(o.sample_periods_s[p]) << ", step " << num(o.amplitude)
     << " rad/s^2, no noise; fixed: b0 = " << num(o.nominal.b0)
     << " 1/(kg m^2), alpha = " << num(o.nominal.alpha)
     << "; kappa scales beta1* = " << num(o.nominal.beta1)
     << " 1/s, beta2* = " << num(o.nominal.beta2) << " (Table 2 roll)\\n"
     << "green: converges, orange: bounded, red: diverges, x: rho >= 1; circle: reference point "
        "kappa = "
     << ref_kappa << ", delta1 = " << num(o.nominal.delta1) << " rad/s\"\n"
     << "set logscale xy\nset xlabel 'gain scale kappa [-]'\nset ylabel 'delta1 [rad/s]'\n"
     << "unset colorbox\nset cbrange [0:2]\n"
     << "set palette defined (0 '#d62728', 1 '#ff7f0e', 2 '#2ca02c')\nset key off\n";
  for (int i = 0; i < n; ++i) {
    const auto& m = *maps[i];
    gp << "$m" << i << " << EOD\n";
    for (std::size_t d = 0; d < m.delta1_values.size(); ++d) {
      for (std::size_t g = 0; g < m.gain_scales.size(); ++g) {
        const double rho = m.spectral_radius[d][g];
        gp << data_num(m.gain_scales[g]) << " " << data_num(m.delta1_values[d]) << " "
           << m.status[d][g] << " " << (std::isfinite(rho) && rho >= 1.0 ? 1 : 0) << "\n";
      }
    }
    gp << "EOD\nset title '" << r.variants[m.variant].label << "'\n"
       << "plot $m" << i << " using 1:2:3 with points pt 5 ps 2.2 lc palette, $m" << i
       << " using 1:($4 > 0 ? $2 : NaN) with points pt 2 ps 1.2 lc rgb '#000000', '+' using ("
       << ref_kappa << "):(" << ref_delta1
       << ") every ::0::0 with points pt 6 ps 3 lw 2.5 lc rgb '#000000'\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

BenchOutputs write_bench_outputs(const EstimatorBenchResult& r, const fs::path& dir, bool plots,
                                 const std::function<void(double)>& progress) {
  BenchOutputs out;
  fs::create_directories(dir);
  {
    // Indented, except one record per line: readable diffs at a reasonable size.
    std::string text = bench_to_json_without_records(r).dump(1);
    text.erase(text.find_last_of('}'));
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    text += ",\n \"records\": [";
    const json recs = bench_records_json(r);
    for (std::size_t i = 0; i < recs.size(); ++i) text += (i ? ",\n  " : "\n  ") + recs[i].dump();
    text += "\n ]\n}\n";
    write_file_atomic(dir / "estimators.json", text);
  }
  out.files.push_back(dir / "estimators.json");
  write_file_atomic(dir / "estimators.md", bench_to_markdown(r));
  out.files.push_back(dir / "estimators.md");
  if (!plots) return out;
  std::vector<std::pair<std::string, std::string>> scripts;
  for (int s = 0; s < static_cast<int>(r.signals.size()); ++s)
    scripts.emplace_back("signal_" + r.signals[s].name + ".png", signal_plot(r, s));
  scripts.emplace_back("convergence_vs_gain.png", sweep_plot(r, false));
  bool any_noise = false;
  for (double s : r.options.noise_std) any_noise = any_noise || s > 0.0;
  if (any_noise) scripts.emplace_back("noise_gain_vs_gain.png", sweep_plot(r, true));
  for (int p = 0; p < static_cast<int>(r.options.sample_periods_s.size()); ++p) {
    std::ostringstream name;
    name << "map_T" << num(r.options.sample_periods_s[p] * 1e3) << "ms.png";
    scripts.emplace_back(name.str(), estimator_bench_map_script(r, p));
  }
  for (std::size_t k = 0; k < scripts.size(); ++k) {
    const auto& [name, script] = scripts[k];
    if (progress) progress(double(k) / double(scripts.size()));
    const auto res = render_png(script, dir / name, dir);
    if (res.rendered) {
      out.files.push_back(dir / name);
    } else {
      out.plot_errors.push_back(name + ": " + res.message);
    }
  }
  if (progress) progress(1.0);
  return out;
}

}  // namespace qc
