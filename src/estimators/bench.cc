// SPDX-License-Identifier: MIT
#include "estimators/bench.h"

#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "control/attitude.h"
#include "core/error.h"
#include "sim/closed_loop.h"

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

/// Runs `count` jobs on `threads` threads; job(i) must write only its own result slot.
void parallel_for(int count, int threads, const std::function<void(int)>& job,
                  const std::function<void(double)>& progress) {
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (int i; (i = next.fetch_add(1)) < count;) {
      job(i);
      const int d = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(static_cast<double>(d) / count);
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min(threads, count));
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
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

Recording record_closed_loop(Scenario scenario, double duration_s, int axis) {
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

std::string fmt(double v, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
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

// ---------------------------------------------------------------------------- configuration

namespace {

class ConfigReader {
 public:
  ConfigReader(const toml::table& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  void check_keys(const toml::table& t, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (!allowed.count(std::string(k.str()))) {
        throw InvalidInput(source_ + ": " + key + ": unknown key");
      }
    }
  }
  const toml::table* table(const std::string& name) const {
    const auto* node = root_.get(name);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) throw InvalidInput(source_ + ": " + name + ": must be a table");
    return node->as_table();
  }
  static double number(const toml::node& n, const std::string& key, const std::string& src) {
    if (auto d = n.value<double>()) return *d;
    throw InvalidInput(src + ": " + key + ": must be a number");
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k,
           double& out) const {
    if (const auto* n = t.get(k)) out = number(*n, join(prefix, k), source_);
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, int& out) const {
    if (const auto* n = t.get(k)) {
      if (auto v = n->value<int64_t>()) {
        out = static_cast<int>(*v);
        return;
      }
      throw InvalidInput(source_ + ": " + join(prefix, k) + ": must be an integer");
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, bool& out) const {
    if (const auto* n = t.get(k)) {
      if (auto v = n->value<bool>()) {
        out = *v;
        return;
      }
      throw InvalidInput(source_ + ": " + join(prefix, k) + ": must be true or false");
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, std::string& out,
           bool& present) const {
    present = false;
    if (const auto* n = t.get(k)) {
      if (auto v = n->value<std::string>()) {
        out = *v;
        present = true;
        return;
      }
      throw InvalidInput(source_ + ": " + join(prefix, k) + ": must be a string");
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k,
           std::vector<double>& out) const {
    if (const auto* n = t.get(k)) {
      const auto* a = n->as_array();
      if (a == nullptr) throw InvalidInput(source_ + ": " + join(prefix, k) + ": must be an array");
      out.clear();
      for (const auto& e : *a) out.push_back(number(e, join(prefix, k), source_));
    }
  }
  bool get_strings(const toml::table& t, const std::string& prefix, const std::string& k,
                   std::vector<std::string>& out) const {
    const auto* n = t.get(k);
    if (n == nullptr) return false;
    const auto* a = n->as_array();
    if (a == nullptr) throw InvalidInput(source_ + ": " + join(prefix, k) + ": must be an array");
    out.clear();
    for (const auto& e : *a) {
      auto v = e.value<std::string>();
      if (!v) throw InvalidInput(source_ + ": " + join(prefix, k) + ": must hold strings");
      out.push_back(*v);
    }
    return true;
  }
  template <std::size_t N, class T>
  void get_fixed(const toml::table& t, const std::string& prefix, const std::string& k,
                 std::array<T, N>& out) const {
    std::vector<double> v;
    get(t, prefix, k, v);
    if (t.get(k) == nullptr) return;
    require(v.size() == N, source_ + ": " + join(prefix, k), v.size(),
            "an array of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<T>(v[i]);
  }
  static std::string join(const std::string& p, const std::string& k) {
    return p.empty() ? k : p + "." + k;
  }
  const std::string& source() const { return source_; }

 private:
  const toml::table& root_;
  std::string source_;
};

}  // namespace

EstimatorBenchOptions parse_bench_config(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw InvalidInput(os.str());
  }
  EstimatorBenchOptions o;
  ConfigReader r(root, source);
  r.check_keys(root, "",
               {"duration_s", "sample_periods_s", "seed", "threads", "estimators", "omega0_match",
                "drive", "closed_loop_duration_s", "gains", "map", "signals", "metrics"});
  r.get(root, "", "duration_s", o.duration_s);
  r.get(root, "", "sample_periods_s", o.sample_periods_s);
  if (const auto* n = root.get("seed")) {
    auto v = n->value<int64_t>();
    if (!v || *v < 0) throw InvalidInput(source + ": seed: must be a non-negative integer");
    o.seed = static_cast<std::uint64_t>(*v);
  }
  r.get(root, "", "threads", o.threads);
  r.get(root, "", "closed_loop_duration_s", o.closed_loop_duration_s);
  std::vector<std::string> names;
  if (r.get_strings(root, "", "estimators", names)) {
    o.estimators.clear();
    for (const auto& s : names) o.estimators.push_back(parse_estimator_kind(s, "estimators"));
  }
  if (r.get_strings(root, "", "omega0_match", names)) {
    o.omega0_matches.clear();
    for (const auto& s : names) o.omega0_matches.push_back(parse_omega0_match(s));
  }
  std::string s;
  bool present = false;
  r.get(root, "", "drive", s, present);
  if (present) o.drive = parse_drive_mode(s);
  if (const auto* g = r.table("gains")) {
    r.check_keys(*g, "gains",
                 {"beta1", "beta2", "b0", "alpha", "delta1", "scales", "delta1_values"});
    r.get(*g, "gains", "beta1", o.nominal.beta1);
    r.get(*g, "gains", "beta2", o.nominal.beta2);
    r.get(*g, "gains", "b0", o.nominal.b0);
    r.get(*g, "gains", "alpha", o.nominal.alpha);
    r.get(*g, "gains", "delta1", o.nominal.delta1);
    r.get(*g, "gains", "scales", o.gain_scales);
    r.get(*g, "gains", "delta1_values", o.delta1_values);
  }
  if (const auto* m = r.table("map")) {
    r.check_keys(*m, "map", {"gain_range", "delta1_range", "points"});
    r.get_fixed(*m, "map", "gain_range", o.map_gain_range);
    r.get_fixed(*m, "map", "delta1_range", o.map_delta1_range);
    r.get_fixed(*m, "map", "points", o.map_points);
  }
  if (const auto* sg = r.table("signals")) {
    r.check_keys(*sg, "signals",
                 {"amplitude", "ramp_slope", "sine_frequencies_hz", "chirp_start_hz",
                  "chirp_end_hz", "recorded", "recorded_axis", "recorded_duration_s", "noise_std"});
    r.get(*sg, "signals", "amplitude", o.amplitude);
    r.get(*sg, "signals", "ramp_slope", o.ramp_slope);
    r.get(*sg, "signals", "sine_frequencies_hz", o.sine_frequencies_hz);
    r.get(*sg, "signals", "chirp_start_hz", o.chirp_start_hz);
    r.get(*sg, "signals", "chirp_end_hz", o.chirp_end_hz);
    r.get(*sg, "signals", "recorded", o.recorded);
    r.get(*sg, "signals", "recorded_axis", s, present);
    if (present) {
      if (s == "roll")
        o.recorded_axis = kRoll;
      else if (s == "pitch")
        o.recorded_axis = kPitch;
      else if (s == "yaw")
        o.recorded_axis = kYaw;
      else
        throw InvalidInput(source + ": signals.recorded_axis = \"" + s +
                           "\": must be \"roll\", \"pitch\" or \"yaw\"");
    }
    r.get(*sg, "signals", "recorded_duration_s", o.recorded_duration_s);
    r.get(*sg, "signals", "noise_std", o.noise_std);
  }
  if (const auto* mt = r.table("metrics")) {
    r.check_keys(*mt, "metrics",
                 {"band_abs", "band_rel", "settle_window_s", "steady_fraction", "divergence_growth",
                  "divergence_factor", "divergence_floor"});
    r.get(*mt, "metrics", "band_abs", o.metrics.band_abs);
    r.get(*mt, "metrics", "band_rel", o.metrics.band_rel);
    r.get(*mt, "metrics", "settle_window_s", o.metrics.settle_window_s);
    r.get(*mt, "metrics", "steady_fraction", o.metrics.steady_fraction);
    r.get(*mt, "metrics", "divergence_growth", o.metrics.divergence_growth);
    r.get(*mt, "metrics", "divergence_factor", o.metrics.divergence_factor);
    r.get(*mt, "metrics", "divergence_floor", o.metrics.divergence_floor);
  }
  o.validate();
  return o;
}

EstimatorBenchOptions load_bench_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("config = \"" + path + "\": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_bench_config(ss.str(), path);
}

// ---------------------------------------------------------------------------------- the run

EstimatorBenchResult run_estimator_bench(const EstimatorBenchOptions& options) {
  options.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  EstimatorBenchResult res;
  res.options = options;
  const auto& o = options;
  const auto table2 = table2_adrc_params();

  // Estimator variants.
  for (auto kind : o.estimators) {
    if (is_nonlinear(kind)) {
      res.variants.push_back({kind, Omega0Match::kBeta1, to_string(kind)});
    } else {
      for (auto m : o.omega0_matches)
        res.variants.push_back({kind, m, to_string(kind) + "@" + to_string(m)});
    }
  }

  // Closed-loop recording and checks.
  Recording rec;
  {
    Scenario sim = paper_sim_scenario();
    rec = record_closed_loop(sim, std::max(o.recorded_duration_s, o.closed_loop_duration_s),
                             o.recorded_axis);
    // Replay: the wrapper fed the simulator's (y, u) must reproduce its z2 bit for bit.
    EstimatorOptions eo;
    eo.kind = EstimatorKind::kNonlinearEuler;
    eo.nonlinear = sim.adrc[o.recorded_axis].eso;
    eo.sample_period_s = sim.sample_period_s;
    auto est = make_estimator(eo);
    est->reset(0.0, 0.0);
    res.replay.axis = axis_name(o.recorded_axis);
    res.replay.samples = static_cast<long>(rec.y.size());
    for (std::size_t k = 0; k < rec.y.size(); ++k) {
      const double d = est->z2() - rec.z2[k];
      res.replay.max_abs_z2_difference =
          std::max(res.replay.max_abs_z2_difference,
                   std::isnan(d) ? std::numeric_limits<double>::infinity() : std::abs(d));
      est->update(rec.y[k], rec.u[k]);
    }
    res.replay.bit_identical = res.replay.max_abs_z2_difference == 0.0;

    auto closed_loop = [&](const std::string& name, Scenario sc) {
      sc.duration_s = std::min(sc.duration_s, o.closed_loop_duration_s);
      const Recording r = record_closed_loop(sc, sc.duration_s, o.recorded_axis);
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
      res.closed_loop.push_back(c);
    };
    closed_loop("paper-sim", paper_sim_scenario());
    Scenario sim2 = paper_sim_scenario();
    sim2.sample_period_s = 0.002;  // the §5.1 flight at §5.2's sample period
    closed_loop("paper-sim at T = 2 ms", sim2);
    closed_loop("paper-experiment", paper_experiment_scenario());
  }

  // Signals.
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
  res.signals.push_back(base(SignalKind::kStep, "step"));
  res.signals.push_back(base(SignalKind::kRamp, "ramp"));
  for (double fr : o.sine_frequencies_hz) {
    auto s = base(SignalKind::kSine, "sine-" + fmt(fr) + "Hz");
    s.frequency_hz = fr;
    res.signals.push_back(s);
  }
  res.signals.push_back(base(SignalKind::kChirp, "chirp"));
  if (o.recorded) {
    auto s = base(SignalKind::kRecorded, std::string("recorded-") + axis_name(o.recorded_axis));
    s.duration_s = o.recorded_duration_s;
    const std::size_t n = std::min(
        rec.f.size(), static_cast<std::size_t>(std::floor(o.recorded_duration_s / 0.001)) + 2);
    s.recorded.assign(rec.f.begin(), rec.f.begin() + static_cast<long>(n));
    s.recorded_period_s = paper_sim_scenario().sample_period_s;
    res.signals.push_back(s);
  }

  const int nv = static_cast<int>(res.variants.size());
  const int ns = static_cast<int>(res.signals.size());
  const int np = static_cast<int>(o.sample_periods_s.size());
  const int ng = static_cast<int>(o.gain_scales.size());
  const int nd = static_cast<int>(o.delta1_values.size());
  const int nn = static_cast<int>(o.noise_std.size());
  const int default_scale = closest_log(o.gain_scales, 1.0);
  const int default_delta = closest_log(o.delta1_values, o.nominal.delta1);

  std::vector<SignalSeries> series(static_cast<std::size_t>(ns * np));
  std::size_t longest = 0;
  for (int s = 0; s < ns; ++s) {
    for (int p = 0; p < np; ++p) {
      series[s * np + p] =
          make_series(res.signals[s], o.sample_periods_s[p], o.nominal.b0, o.drive);
      longest = std::max(longest, series[s * np + p].t.size());
    }
  }
  const std::vector<double> normal = standard_normal_sequence(o.seed, longest);

  const int sweep_cases = nv * ns * np * ng * nd;
  const int map_gains = o.map_points[0];
  const int map_deltas = o.map_points[1];
  const std::vector<double> map_g = geometric(o.map_gain_range[0], o.map_gain_range[1], map_gains);
  const std::vector<double> map_d =
      geometric(o.map_delta1_range[0], o.map_delta1_range[1], map_deltas);
  const int map_cases = nv * np * map_gains * map_deltas;
  const std::array<const char*, 3> axes{"roll", "pitch", "yaw"};
  const int stab_cases = 3 * np * nv;

  res.records.resize(static_cast<std::size_t>(sweep_cases * nn));
  std::vector<Trace> traces(static_cast<std::size_t>(nv * ns * np));
  std::vector<int> map_status(static_cast<std::size_t>(map_cases));
  std::vector<double> map_rho(static_cast<std::size_t>(map_cases));
  res.stability.resize(static_cast<std::size_t>(stab_cases));
  const int step_signal = 0;

  auto job = [&](int i) {
    if (i < sweep_cases) {
      int r = i;
      const int d = r % nd;
      r /= nd;
      const int g = r % ng;
      r /= ng;
      const int p = r % np;
      r /= np;
      const int s = r % ns;
      r /= ns;
      const int v = r;
      // δ1 does not enter a linear ESO matched on β1: only its default δ1 is run.
      if (!is_nonlinear(res.variants[v].kind) && res.variants[v].match == Omega0Match::kBeta1 &&
          d != default_delta)
        return;
      const auto& ser = series[s * np + p];
      const EstimatorOptions eo = variant_options(res.variants[v], o.nominal, o.gain_scales[g],
                                                  o.delta1_values[d], o.sample_periods_s[p]);
      const auto stab = linearised_error_map(eo);
      const std::vector<double> clean = run_estimator(eo, ser, normal, 0.0);
      for (int k = 0; k < nn; ++k) {
        BenchRecord& br = res.records[static_cast<std::size_t>(i * nn + k)];
        br.variant = v;
        br.signal = s;
        br.period = p;
        br.gain_scale = o.gain_scales[g];
        br.delta1 = o.delta1_values[d];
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
          const auto noisy = run_estimator(eo, ser, normal, o.noise_std[k]);
          std::vector<double> noise(ser.t.size());
          for (std::size_t j = 0; j < noise.size(); ++j) noise[j] = o.noise_std[k] * normal[j];
          br.metrics = compute_metrics(ser.t, ser.f, noisy, o.metrics, &clean, &noise);
        }
      }
      if (g == default_scale && d == default_delta) {
        Trace& tr = traces[static_cast<std::size_t>((v * ns + s) * np + p)];
        tr.variant = v;
        tr.signal = s;
        tr.period = p;
        tr.t = ser.t;
        tr.f = ser.f;
        tr.z2 = clean;
      }
    } else if (i < sweep_cases + map_cases) {
      int r = i - sweep_cases;
      const int gi = r % map_gains;
      r /= map_gains;
      const int di = r % map_deltas;
      r /= map_deltas;
      const int p = r % np;
      r /= np;
      const int v = r;
      const EstimatorOptions eo =
          variant_options(res.variants[v], o.nominal, map_g[gi], map_d[di], o.sample_periods_s[p]);
      const auto& ser = series[step_signal * np + p];
      const auto m = compute_metrics(ser.t, ser.f, run_estimator(eo, ser, normal, 0.0), o.metrics);
      map_status[i - sweep_cases] =
          m.diverged ? 0 : (std::isfinite(m.convergence_time_abs_s) ? 2 : 1);
      const auto stab = linearised_error_map(eo);
      map_rho[i - sweep_cases] = stab.defined ? stab.spectral_radius : EstimateMetrics::kNull;
    } else {
      int r = i - sweep_cases - map_cases;
      const int v = r % nv;
      r /= nv;
      const int p = r % np;
      r /= np;
      const int a = r;
      EsoGains g = table2[a].eso;
      g.alpha = o.nominal.alpha;
      g.delta1 = o.nominal.delta1;
      StabilityRow& row = res.stability[static_cast<std::size_t>(i - sweep_cases - map_cases)];
      row.axis = axes[a];
      row.sample_period_s = o.sample_periods_s[p];
      row.variant = v;
      row.options = variant_options(res.variants[v], g, 1.0, g.delta1, o.sample_periods_s[p]);
      row.stability = linearised_error_map(row.options);
      const auto& ser = series[step_signal * np + p];
      const auto z2 = run_estimator(row.options, ser, normal, 0.0);
      const auto m = compute_metrics(ser.t, ser.f, z2, o.metrics);
      row.simulated_diverged = m.diverged;
      row.simulated_converged = std::isfinite(m.convergence_time_abs_s);
      row.simulated_final_abs_error = std::abs(z2.back() - ser.f.back());
      row.agrees = row.stability.defined && (row.stability.stable == !row.simulated_diverged);
    }
  };
  parallel_for(sweep_cases + map_cases + stab_cases, o.threads, job, o.progress);

  for (auto& t : traces) {
    if (!t.t.empty()) res.traces.push_back(std::move(t));
  }
  std::erase_if(res.records, [](const BenchRecord& b) { return b.beta1 == 0.0; });  // skipped
  for (int v = 0; v < nv; ++v) {
    for (int p = 0; p < np; ++p) {
      ConvergenceMap cm;
      cm.variant = v;
      cm.period = p;
      cm.gain_scales = map_g;
      cm.delta1_values = map_d;
      cm.status.assign(map_deltas, std::vector<int>(map_gains));
      cm.spectral_radius.assign(map_deltas, std::vector<double>(map_gains));
      for (int di = 0; di < map_deltas; ++di) {
        for (int gi = 0; gi < map_gains; ++gi) {
          const int idx = ((v * np + p) * map_deltas + di) * map_gains + gi;
          cm.status[di][gi] = map_status[idx];
          cm.spectral_radius[di][gi] = map_rho[idx];
        }
      }
      res.maps.push_back(std::move(cm));
    }
  }

  // Verdict and findings on the paper's ESO with Table 2 gains.
  res.paper_eso_stable_at_all_periods = true;
  for (const auto& row : res.stability) {
    if (res.variants[row.variant].kind != EstimatorKind::kNonlinearEuler) continue;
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
  res.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace qc
