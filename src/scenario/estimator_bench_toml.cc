// SPDX-License-Identifier: MIT
#include "quadcert/scenario/estimator_bench_toml.h"

#include <toml++/toml.h>

#include <array>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "quadcert/control/attitude.h"
#include "quadcert/core/error.h"
#include "quadcert/scenario/toml_reader.h"

namespace qc {

namespace {

/// Reads the configuration's keys with the scenario reader's machinery
/// (scenario/toml_reader.h): every problem names "<file>:<line>:<column>: <key>", and the
/// place that set each key is kept for the range errors of validate().
class ConfigReader {
 public:
  ConfigReader(const toml::table& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  void check_keys(const toml::table& t, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      if (!allowed.count(std::string(k.str()))) {
        std::string known;
        for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
        throw InvalidInput(toml_location(source_, k.source()) + ": unknown key '" +
                           join(prefix, std::string(k.str())) + "' (known keys" +
                           (prefix.empty() ? "" : " of [" + prefix + "]") + ": " + known + ")");
      }
    }
  }
  const toml::table* table(const std::string& name) const {
    const auto* node = root_.get(name);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) fail(*node, name, "expected a table");
    return node->as_table();
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k,
           double& out) const {
    if (const auto* n = found(t, prefix, k)) out = number(*n, join(prefix, k));
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, int& out) const {
    if (const auto* n = found(t, prefix, k)) {
      // value_exact: integers only (value<int64_t>() would convert a float, undefined
      // behaviour for one beyond 2^63: toml_reader.h toml_integer).
      const auto v = n->value_exact<int64_t>();
      if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
        fail(*n, join(prefix, k), "expected an integer");
      out = static_cast<int>(*v);
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, bool& out) const {
    if (const auto* n = found(t, prefix, k)) {
      if (!n->is_boolean()) fail(*n, join(prefix, k), "expected true or false");
      out = *n->value<bool>();
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k, std::string& out,
           bool& present) const {
    present = false;
    if (const auto* n = found(t, prefix, k)) {
      if (!n->is_string()) fail(*n, join(prefix, k), "expected a string");
      out = *n->value<std::string>();
      present = true;
    }
  }
  void get(const toml::table& t, const std::string& prefix, const std::string& k,
           std::vector<double>& out) const {
    if (const auto* n = found(t, prefix, k)) {
      const auto* a = n->as_array();
      if (a == nullptr) fail(*n, join(prefix, k), "expected an array of numbers");
      out.clear();
      for (const auto& e : *a) out.push_back(number(e, join(prefix, k)));
    }
  }
  bool get_strings(const toml::table& t, const std::string& prefix, const std::string& k,
                   std::vector<std::string>& out) const {
    const auto* n = found(t, prefix, k);
    if (n == nullptr) return false;
    const auto* a = n->as_array();
    if (a == nullptr) fail(*n, join(prefix, k), "expected an array of strings");
    out.clear();
    for (const auto& e : *a) {
      if (!e.is_string()) fail(e, join(prefix, k), "expected an array of strings");
      out.push_back(*e.value<std::string>());
    }
    return true;
  }
  template <std::size_t N, class T>
  void get_fixed(const toml::table& t, const std::string& prefix, const std::string& k,
                 std::array<T, N>& out) const {
    const auto* n = t.get(k);
    if (n == nullptr) return;
    std::vector<double> v;
    get(t, prefix, k, v);
    if (v.size() != N)
      fail(*n, join(prefix, k), "expected an array of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) {
      if constexpr (std::is_integral_v<T>) {
        if (v[i] != std::floor(v[i]) || std::abs(v[i]) > double(std::numeric_limits<T>::max()))
          fail(*n, join(prefix, k), "expected integers");
      }
      out[i] = static_cast<T>(v[i]);
    }
  }
  static std::string join(const std::string& p, const std::string& k) {
    return p.empty() ? k : p + "." + k;
  }
  /// "<file>:<line>:<column>" of a node.
  std::string where(const toml::node& n) const { return toml_location(source_, n.source()); }
  /// Where each key read so far was set.
  const TomlOrigins& origins() const { return origins_; }

 private:
  /// The node of key k (nullptr when absent); records where it was set.
  const toml::node* found(const toml::table& t, const std::string& prefix,
                          const std::string& k) const {
    const auto* n = t.get(k);
    if (n != nullptr) origins_[join(prefix, k)] = toml_location(source_, n->source());
    return n;
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& key,
                         const std::string& expected) const {
    throw InvalidInput(toml_location(source_, n.source()) + ": " + key + ": " + expected +
                       ", got " + describe_toml_type(n));
  }
  double number(const toml::node& n, const std::string& key) const {
    if (const auto d = toml_number(n)) return *d;
    fail(n, key, "expected a number");
  }

  const toml::table& root_;
  std::string source_;
  mutable TomlOrigins origins_;
};

EstimatorBenchOptions read_bench_config(const ConfigReader& r, const toml::table& root);

}  // namespace

EstimatorBenchOptions parse_bench_config(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  ConfigReader r(root, source);
  try {
    EstimatorBenchOptions o = read_bench_config(r, root);
    o.validate();
    return o;
  } catch (const InvalidInput& e) {
    // Messages of the reader already start with "<file>:"; the others (enum names, ranges)
    // get the place that set their key.
    if (std::string(e.what()).rfind(source + ":", 0) == 0) throw;
    throw InvalidInput(at_origin(e, r.origins(), source));
  }
}

namespace {

EstimatorBenchOptions read_bench_config(const ConfigReader& r, const toml::table& root) {
  EstimatorBenchOptions o;
  r.check_keys(root, "",
               {"duration_s", "sample_periods_s", "seed", "threads", "estimators", "omega0_match",
                "drive", "closed_loop_duration_s", "gains", "map", "signals", "metrics"});
  r.get(root, "", "duration_s", o.duration_s);
  r.get(root, "", "sample_periods_s", o.sample_periods_s);
  if (const auto* n = root.get("seed")) {
    const auto v = n->value_exact<int64_t>();  // integers only: see get(..., int&)
    if (!v || *v < 0)
      throw InvalidInput(r.where(*n) + ": seed: expected an integer >= 0, got " +
                         (n->is_integer() ? std::to_string(*v) : describe_toml_type(*n)));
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
        throw InvalidInput("signals.recorded_axis = \"" + s +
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
  return o;
}

}  // namespace

EstimatorBenchOptions load_bench_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("config = \"" + path + "\": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_bench_config(ss.str(), path);
}

}  // namespace qc
