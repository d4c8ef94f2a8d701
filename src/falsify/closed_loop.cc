// SPDX-License-Identifier: MIT
#include "quadcert/falsify/closed_loop.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/model/plant.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {

namespace {

/// A formula's horizon may exceed duration_s by this share of a sample (rounding).
constexpr double kSampleSlack = 1e-6;

const char* const kChannelNames[kClosedLoopChannels] = {
    "force.x", "force.y", "force.z", "torque.roll", "torque.pitch", "torque.yaw"};

std::string channel_list() {
  std::string s;
  for (const char* c : kChannelNames) s += (s.empty() ? "" : ", ") + std::string(c);
  return s + ", or none";
}

/// How a search variable changes the scenario, and the smallest value it may take.
struct VariableDef {
  std::string name;
  std::string help;
  double min;          ///< values must be >= min ...
  bool min_exclusive;  ///< ... or > min
  std::function<void(ClosedLoopSetup&, double)> apply;
};

const std::vector<VariableDef>& variable_table() {
  static const std::vector<VariableDef> t = [] {
    constexpr double kAny = -std::numeric_limits<double>::infinity();
    std::vector<VariableDef> v;
    const char* const pos[3] = {"x", "y", "z"};
    const char* const vel[3] = {"vx", "vy", "vz"};
    const char* const ang[3] = {"roll", "pitch", "yaw"};
    for (std::size_t i = 0; i < 3; ++i) {
      v.push_back({std::string("initial.") + pos[i], "offset added to the initial position [m]",
                   kAny, false,
                   [i](ClosedLoopSetup& s, double x) { s.initial.position_m[i] += x; }});
      v.push_back({std::string("initial.") + vel[i], "offset added to the initial velocity [m/s]",
                   kAny, false,
                   [i](ClosedLoopSetup& s, double x) { s.initial.velocity_m_s[i] += x; }});
      v.push_back({std::string("initial.") + ang[i], "offset added to the initial angle [rad]",
                   kAny, false,
                   [i](ClosedLoopSetup& s, double x) { s.initial.angle_rad[i] += x; }});
      v.push_back({std::string("initial.") + ang[i] + "_rate",
                   "offset added to the initial Euler-angle rate [rad/s]", kAny, false,
                   [i](ClosedLoopSetup& s, double x) { s.initial.rate_rad_s[i] += x; }});
      v.push_back(
          {std::string("gust.amplitude.") + pos[i], "replaces the 1-cosine gust amplitude [N]",
           kAny, false,
           [i](ClosedLoopSetup& s, double x) { s.disturbance.force.gust_amplitude_N[i] = x; }});
      v.push_back({std::string("turbulence.intensity.") + pos[i],
                   "replaces the turbulence intensity sigma [N]", 0.0, false,
                   [i](ClosedLoopSetup& s, double x) {
                     s.disturbance.force.turbulence_intensity_N[i] = x;
                   }});
    }
    v.push_back({"gust.start_s", "replaces the gust start time [s]", 0.0, false,
                 [](ClosedLoopSetup& s, double x) { s.disturbance.force.gust_start_s = x; }});
    v.push_back({"gust.duration_s", "replaces the gust duration [s]", 0.0, true,
                 [](ClosedLoopSetup& s, double x) { s.disturbance.force.gust_duration_s = x; }});
    v.push_back({"turbulence.correlation_time_s", "replaces the turbulence correlation time [s]",
                 0.0, true, [](ClosedLoopSetup& s, double x) {
                   s.disturbance.force.turbulence_correlation_time_s = x;
                 }});
    return v;
  }();
  return t;
}

const VariableDef* find_variable(const std::string& name) {
  for (const auto& d : variable_table())
    if (d.name == name) return &d;
  return nullptr;
}

std::string variable_list() {
  std::string s;
  for (const auto& d : variable_table()) s += (s.empty() ? "" : ", ") + d.name;
  return s;
}

double parse_finite(const std::string& text, const std::string& key, const std::string& what) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) {
    throw InvalidInput(key + ": " + what + " '" + text + "' is not a finite number");
  }
  return v;
}

using SignalFn = std::function<double(const SampleRecord&)>;

/// The STL signals: trajectory.csv's columns (report/trajectory_csv.cc, same order, names and
/// values) but t_s, then the derived ones.
const std::vector<std::pair<std::string, SignalFn>>& signal_table() {
  static const std::vector<std::pair<std::string, SignalFn>> t = [] {
    std::vector<std::pair<std::string, SignalFn>> c;
    const char* const pos[3] = {"x_m", "y_m", "z_m"};
    const char* const vel[3] = {"vx_m_s", "vy_m_s", "vz_m_s"};
    const char* const ax[3] = {"roll", "pitch", "yaw"};
    for (int i = 0; i < 3; ++i)
      c.push_back({pos[i], [i](const SampleRecord& r) { return r.state[std::size_t(kX + i)]; }});
    for (int i = 0; i < 3; ++i)
      c.push_back({vel[i], [i](const SampleRecord& r) { return r.state[std::size_t(kVx + i)]; }});
    for (int i = 0; i < 3; ++i)
      c.push_back({std::string(ax[i]) + "_rad",
                   [i](const SampleRecord& r) { return r.state[std::size_t(kPhi + i)]; }});
    for (int i = 0; i < 3; ++i)
      c.push_back({std::string(ax[i]) + "_rate_rad_s",
                   [i](const SampleRecord& r) { return r.state[std::size_t(kPhiDot + i)]; }});
    const char* const pos_ref[3] = {"x_ref_m", "y_ref_m", "z_ref_m"};
    const char* const vel_ref[3] = {"vx_ref_m_s", "vy_ref_m_s", "vz_ref_m_s"};
    const char* const acc_ref[3] = {"ax_ref_m_s2", "ay_ref_m_s2", "az_ref_m_s2"};
    const char* const err[3] = {"x_err_m", "y_err_m", "z_err_m"};
    for (std::size_t i = 0; i < 3; ++i)
      c.push_back({pos_ref[i], [i](const SampleRecord& r) { return r.ref_position_m[i]; }});
    for (std::size_t i = 0; i < 3; ++i)
      c.push_back({vel_ref[i], [i](const SampleRecord& r) { return r.ref_velocity_m_s[i]; }});
    for (std::size_t i = 0; i < 3; ++i)
      c.push_back({acc_ref[i], [i](const SampleRecord& r) { return r.ref_accel_m_s2[i]; }});
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({err[i], [i](const SampleRecord& r) {
                     return r.state[std::size_t(kX) + i] - r.ref_position_m[i];
                   }});
    }
    const auto err_norm = [](const SampleRecord& r, std::size_t axes) {
      double e2 = 0.0;
      for (std::size_t i = 0; i < axes; ++i) {
        const double e = r.state[std::size_t(kX) + i] - r.ref_position_m[i];
        e2 += e * e;
      }
      return std::sqrt(e2);
    };
    c.push_back({"position_error_m", [err_norm](const SampleRecord& r) { return err_norm(r, 3); }});
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({"tau" + std::to_string(i + 1) + "_m_s2",
                   [i](const SampleRecord& r) { return r.virtual_accel[i]; }});
    }
    c.push_back({"thrust_cmd_N", [](const SampleRecord& r) { return r.thrust_cmd_N; }});
    c.push_back({"thrust_applied_N", [](const SampleRecord& r) { return r.thrust_applied_N; }});
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({std::string(ax[i]) + "_target_rad",
                   [i](const SampleRecord& r) { return r.target_angle_rad[i]; }});
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string a = ax[i];
      c.push_back(
          {a + "_rate_ref_rad_s", [i](const SampleRecord& r) { return r.rate_ref_rad_s[i]; }});
      c.push_back({a + "_z1", [i](const SampleRecord& r) { return r.z1[i]; }});
      c.push_back({a + "_z2", [i](const SampleRecord& r) { return r.z2[i]; }});
      c.push_back({a + "_f_true", [i](const SampleRecord& r) { return r.f_true[i]; }});
      c.push_back(
          {a + "_torque_cmd_Nm", [i](const SampleRecord& r) { return r.torque_cmd_Nm[i]; }});
      c.push_back({a + "_torque_applied_Nm",
                   [i](const SampleRecord& r) { return r.torque_applied_Nm[i]; }});
    }
    for (std::size_t i = 0; i < 4; ++i) {
      c.push_back({"rotor" + std::to_string(i + 1) + "_rad_s",
                   [i](const SampleRecord& r) { return r.rotor_speed_rad_s[i]; }});
    }
    c.push_back({"saturated", [](const SampleRecord& r) { return r.saturated ? 1.0 : 0.0; }});
    const char* const force[3] = {"ext_fx_N", "ext_fy_N", "ext_fz_N"};
    for (std::size_t i = 0; i < 3; ++i)
      c.push_back({force[i], [i](const SampleRecord& r) { return r.ext_force_N[i]; }});
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({"ext_" + std::string(ax[i]) + "_torque_Nm",
                   [i](const SampleRecord& r) { return r.ext_torque_Nm[i]; }});
    }
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({std::string(ax[i]) + "_meas_rad",
                   [i](const SampleRecord& r) { return r.measured_angle_rad[i]; }});
    }
    for (std::size_t i = 0; i < 3; ++i) {
      c.push_back({std::string(ax[i]) + "_rate_meas_rad_s",
                   [i](const SampleRecord& r) { return r.measured_rate_rad_s[i]; }});
    }
    // Derived signals.
    constexpr double kDegPerRad = 180.0 / kPi;
    c.push_back({"tilt_rad", [](const SampleRecord& r) {
                   return tilt_rad(r.state[std::size_t(kPhi)], r.state[std::size_t(kTheta)]);
                 }});
    c.push_back({"tilt_deg", [](const SampleRecord& r) {
                   return tilt_rad(r.state[std::size_t(kPhi)], r.state[std::size_t(kTheta)]) *
                          kDegPerRad;
                 }});
    c.push_back(
        {"horizontal_error_m", [err_norm](const SampleRecord& r) { return err_norm(r, 2); }});
    c.push_back({"rotor_speed_min_rad_s", [](const SampleRecord& r) {
                   return *std::min_element(r.rotor_speed_rad_s.begin(), r.rotor_speed_rad_s.end());
                 }});
    c.push_back({"rotor_speed_max_rad_s", [](const SampleRecord& r) {
                   return *std::max_element(r.rotor_speed_rad_s.begin(), r.rotor_speed_rad_s.end());
                 }});
    return c;
  }();
  return t;
}

/// Whether `text` has the threshold form NAME<=REST / NAME>=REST with NAME a word that is
/// no STL signal (so that every spec the threshold form read before is still read by it).
bool is_threshold_form(const std::string& text) {
  auto rel = text.find("<=");
  if (rel == std::string::npos) rel = text.find(">=");
  if (rel == std::string::npos || rel == 0) return false;
  const std::string name = text.substr(0, rel);
  for (char ch : name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.')) return false;
  }
  const auto& names = stl_signal_names();
  return std::find(names.begin(), names.end(), name) == names.end();
}

}  // namespace

const std::vector<std::string>& stl_signal_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, fn] : signal_table()) out.push_back(name);
    return out;
  }();
  return names;
}

std::function<double(const SampleRecord&)> stl_signal(const std::string& name) {
  for (const auto& [n, fn] : signal_table())
    if (n == name) return fn;
  throw InvalidInput("signal = " + name + ": not an STL signal (see stl_signal_names())");
}

void set_closed_loop_spec(ClosedLoopFalsifySetup& s, const std::string& text) {
  if (is_threshold_form(text)) {
    s.spec = parse_threshold_spec(text);
    s.requirement.reset();
    return;
  }
  s.requirement = parse_stl(text, stl_signal_names());
}

std::string ClosedLoopFalsifySetup::spec_text() const {
  return requirement ? requirement->text : spec.text();
}

const char* closed_loop_channel_name(int channel) { return kChannelNames[channel]; }

std::vector<int> parse_closed_loop_channels(const std::string& text) {
  std::vector<int> out;
  if (text == "none") return out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string word =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int found = -1;
    for (int c = 0; c < kClosedLoopChannels; ++c)
      if (word == kChannelNames[c]) found = c;
    if (found < 0) {
      throw InvalidInput("channels = " + text + ": unknown channel '" + word +
                         "' (allowed: a comma-separated list of " + channel_list() + ")");
    }
    if (std::find(out.begin(), out.end(), found) != out.end()) {
      throw InvalidInput("channels = " + text + ": channel " + word + " is given twice");
    }
    out.push_back(found);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string ThresholdSpec::text() const {
  return metric + (at_most ? "<=" : ">=") + format_number(bound);
}

double ThresholdSpec::robustness(double value) const {
  return at_most ? bound - value : value - bound;
}

std::vector<std::string> spec_metric_names() {
  std::vector<std::string> out;
  const SimulationResult none;
  for (const auto& [name, value] : run_metrics(none)) out.push_back(name);
  for (const auto& [name, value] : axis_run_metrics(none)) out.push_back(name);
  return out;
}

ThresholdSpec parse_threshold_spec(const std::string& text) {
  ThresholdSpec s;
  auto rel = text.find("<=");
  s.at_most = true;
  if (rel == std::string::npos) {
    rel = text.find(">=");
    s.at_most = false;
  }
  if (rel == std::string::npos) {
    throw InvalidInput("spec = " + text +
                       ": expected METRIC<=BOUND or METRIC>=BOUND (for example "
                       "max_position_error_after_3s_m<=0.02)");
  }
  s.metric = text.substr(0, rel);
  const auto names = spec_metric_names();
  if (std::find(names.begin(), names.end(), s.metric) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InvalidInput("spec = " + text + ": unknown metric '" + s.metric + "' (allowed: " + list +
                       ")");
  }
  s.bound = parse_finite(text.substr(rel + 2), "spec = " + text, "the bound");
  return s;
}

std::vector<std::pair<std::string, std::string>> search_variable_names() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& d : variable_table()) out.emplace_back(d.name, d.help);
  return out;
}

SearchVariable parse_search_variable(const std::string& name, const std::string& range,
                                     const std::string& key) {
  const VariableDef* d = find_variable(name);
  if (d == nullptr) {
    throw InvalidInput(key + "=" + range + ": unknown search variable '" + name +
                       "' (allowed: search." + variable_list() + ")");
  }
  const auto comma = range.find(',');
  if (comma == std::string::npos) {
    throw InvalidInput(key + "=" + range + ": expected LO,HI (for example " + key + "=-0.5,0.5)");
  }
  SearchVariable v{name, parse_finite(range.substr(0, comma), key, "the lower bound"),
                   parse_finite(range.substr(comma + 1), key, "the upper bound")};
  if (!(v.lo < v.hi)) {
    throw InvalidInput(key + "=" + range + ": empty or inverted interval (need LO < HI)");
  }
  if (v.lo < d->min || (d->min_exclusive && v.lo <= d->min)) {
    throw InvalidInput(key + "=" + range + ": the lower bound must be " +
                       (d->min_exclusive ? "> " : ">= ") + format_number(d->min));
  }
  return v;
}

void ClosedLoopFalsifySetup::validate() const {
  scenario.validate();
  if (requirement) {
    // A sample's worth of slack: the last sample is at duration_s up to rounding.
    const double T = scenario.sample_period_s;
    const double horizon = requirement->horizon_s();
    // The trace holds the controller samples t_k = kT, k = 0 .. N - 1 (N = duration_s / T).
    const double last_sample_s = double(sample_count(scenario) - 1) * T;
    if (horizon > last_sample_s + kSampleSlack * T) {
      throw InvalidInput(
          "spec = " + requirement->text + ": the formula reads " + format_number(horizon) +
          " s of trace (its horizon) but the trace's last sample is at t = " +
          format_number(last_sample_s) + " s (duration_s = " + format_number(scenario.duration_s) +
          " s less one sample period; " + "allowed: horizon <= " + format_number(last_sample_s) +
          " s; raise horizon_s or shorten the intervals)");
    }
    requirement->check_sampling(T);
  }
  if (channels.empty() && variables.empty()) {
    throw InvalidInput(
        "channels = none: nothing to search (select a channel or a search.* variable)");
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (find_variable(variables[i].name) == nullptr) {
      throw InvalidInput("search." + variables[i].name +
                         ": unknown search variable (allowed: " + variable_list() + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (variables[j].name == variables[i].name) {
        throw InvalidInput("search." + variables[i].name + ": given twice");
      }
    }
  }
}

std::vector<double> closed_loop_lower(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c) {
  std::vector<double> out;
  const auto block = c.lower();
  for (std::size_t k = 0; k < s.channels.size(); ++k)
    out.insert(out.end(), block.begin(), block.end());
  for (const auto& v : s.variables) out.push_back(v.lo);
  return out;
}

std::vector<double> closed_loop_upper(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c) {
  std::vector<double> out;
  const auto block = c.upper();
  for (std::size_t k = 0; k < s.channels.size(); ++k)
    out.insert(out.end(), block.begin(), block.end());
  for (const auto& v : s.variables) out.push_back(v.hi);
  return out;
}

std::vector<std::string> closed_loop_parameter_names(const ClosedLoopFalsifySetup& s,
                                                     const DisturbanceClass& c) {
  std::vector<std::string> out;
  const auto block = c.parameter_names();
  for (int ch : s.channels) {
    for (const auto& n : block) out.push_back(std::string(kChannelNames[ch]) + "." + n);
  }
  for (const auto& v : s.variables) out.push_back("search." + v.name);
  return out;
}

ClosedLoopFalsifyRun run_closed_loop(const ClosedLoopFalsifySetup& s, const DisturbanceClass& c,
                                     const std::vector<double>& p, bool keep_log) {
  const std::size_t block = std::size_t(c.dimension());
  const std::size_t n = s.channels.size() * block + s.variables.size();
  require(p.size() == n, "parameter vector length", double(p.size()), std::to_string(n));
  ClosedLoopFalsifyRun run;
  run.scenario = s.scenario;
  for (std::size_t j = 0; j < s.variables.size(); ++j) {
    const SearchVariable& v = s.variables[j];
    const double x = p[s.channels.size() * block + j];
    require(x >= v.lo && x <= v.hi, "search." + v.name, x,
            "in [" + format_number(v.lo) + ", " + format_number(v.hi) + "]");
    find_variable(v.name)->apply(run.scenario, x);
  }
  const double T = run.scenario.sample_period_s;
  const long samples = sample_count(run.scenario);
  run.series.sample_period_s = T;
  run.series.force_N.assign(std::size_t(samples), {});
  run.series.torque_Nm.assign(std::size_t(samples), {});
  for (std::size_t k = 0; k < s.channels.size(); ++k) {
    const auto first = p.begin() + std::ptrdiff_t(k * block);
    const Disturbance d(c, std::vector<double>(first, first + std::ptrdiff_t(block)));
    const int ch = s.channels[k];
    for (long i = 0; i < samples; ++i) {
      const double value = d.value(double(i) * T);  // held over [t_i, t_i+1)
      if (ch < 3) {
        run.series.force_N[std::size_t(i)][std::size_t(ch)] = value;
      } else {
        run.series.torque_Nm[std::size_t(i)][std::size_t(ch - 3)] = value;
      }
    }
  }
  SimulationOptions o;
  o.keep_log = keep_log;
  o.added_disturbance = &run.series;
  std::vector<SignalFn> fns;  // the requirement's signals, read at every sample
  if (s.requirement) {
    for (const auto& name : s.requirement->signals) fns.push_back(stl_signal(name));
    run.trace.sample_period_s = T;
    run.trace.columns.assign(fns.size(), {});
    for (auto& col : run.trace.columns) col.reserve(std::size_t(samples) + 1);
    o.observer = [&run, &fns](const SampleRecord& r) {
      for (std::size_t i = 0; i < fns.size(); ++i) run.trace.columns[i].push_back(fns[i](r));
    };
  }
  run.result = simulate(run.scenario, o);
  return run;
}

double requirement_robustness(const ClosedLoopFalsifySetup& s, const ClosedLoopFalsifyRun& run) {
  if (!s.requirement) return s.spec.robustness(spec_metric(s.spec, run.result));
  if (run.trace.columns.empty() || run.trace.columns[0].empty())
    return std::numeric_limits<double>::quiet_NaN();
  return stl_robustness(*s.requirement, run.trace);
}

double spec_metric(const ThresholdSpec& spec, const SimulationResult& result) {
  for (const auto& [name, value] : run_metrics(result))
    if (name == spec.metric) return value;
  for (const auto& [name, value] : axis_run_metrics(result))
    if (name == spec.metric) return value;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace qc
