// SPDX-License-Identifier: MIT
#include "quadcert/scenario/gain_region_toml.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "quadcert/core/format.h"
#include "quadcert/scenario/scenario.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/sim/closed_loop.h"
#include "quadcert/sim/run_metrics.h"

namespace qc {

namespace {

// ---------------------------------------------------------------------------------------------
// Presets: TOML texts read by the same reader as a file.
// ---------------------------------------------------------------------------------------------

struct Preset {
  const char* name;
  const char* text;
};

// The ranges are chosen to contain Table 2 / Table 1 and the boundaries derived in
// proofs/errata.md (Findings); the depths keep each preset near a few seconds.
const Preset kPresets[] = {
    {"eso-gains",
     R"(# beta1, beta2 of the roll ESO at the scenario's delta1 and T (Table 2: 1400, 29000)
scenario = "paper-sim"
conditions = ["eso-linear-discrete", "eso-condition"]
attitude_axes = ["roll"]
max_depth = 24
resolution = 256
# boundary boxes split to 1/1024 of the range, below the 1/256 pixel (undecided < 1 %)
min_relative_width = 0.0009765625
[parameters]
"attitude.roll.beta1" = [1.0, 4000.0]
"attitude.roll.beta2" = [0.0, 4.0e5]
)"},
    {"eso-delta-T",
     R"(# delta1 and T of the roll ESO at Table 2's beta1, beta2 (the paper: T = 1 ms, 2 ms)
scenario = "paper-sim"
conditions = ["eso-linear-discrete"]
attitude_axes = ["roll"]
max_depth = 24
resolution = 256
[parameters]
"attitude.roll.delta1" = [0.0005, 0.02]
"scenario.sample_period_s" = [0.0002, 0.003]
)"},
    {"eso-roa",
     R"(# region of attraction of the roll ESO error map (omega = 0) at Table 2 and the scenario's T
scenario = "paper-sim"
conditions = ["eso-discrete-roa"]
attitude_axes = ["roll"]
max_depth = 40
resolution = 65536
[parameters]
"eso_discrete_roa.e1_rad_s" = [-2.0, 2.0]
"eso_discrete_roa.e2_rad_s2" = [-2000.0, 2000.0]
)"},
    {"position-gains",
     R"(# m, n of the z law (the notes' 5, 0.5) at Table 1's x, y gains: thrust tau3 + g > 0 and the
# largest commanded tilt below a limit (60 deg: illustrative, the paper states only 90 deg)
scenario = "paper-sim"
conditions = ["position-saturation"]
max_depth = 24
resolution = 256
[parameters]
"position.z.m" = [0.0, 8.0]
"position.z.n" = [0.0, 2.0]
[values]
"position_saturation.max_tilt_deg" = 60.0
)"},
    {"alpha1-m1", R"(# alpha1 of the roll NLSEF against M1 of condition (23) at a given zeta0
scenario = "paper-sim"
conditions = ["theorem2-23"]
attitude_axes = ["roll"]
max_depth = 24
resolution = 256
[parameters]
"attitude.roll.alpha1" = [0.5, 60.0]
"theorem2_23.m1" = [0.0, 20.0]
)"},
    {"v1-ultimate-bound",
     R"(# k, l of the x law against the annulus radius r where V1' < 0 under |d| <= D (Table 1:
# k = 2.3, l = 7.5); the map is the (k, l) slice at the reference r. v1-decrease is monotone
# in r: each (k, l) box is cut in r at its two thresholds and only k and l are bisected
# (15 levels: cells of 1/256 in k by 1/128 in l)
scenario = "paper-sim"
conditions = ["v1-decrease"]
position_axis = "x"
max_depth = 15
resolution = 256
[parameters]
"position.x.k" = [1.5, 3.5]
"position.x.l" = [5.0, 10.0]
"v1_decrease.r" = [0.25, 2.0]
[values]
"v1_decrease.r_outer" = 20.0
"v1_decrease.d_bound_m_s2" = 0.25
[reference]
"v1_decrease.r" = 1.0
)"},
    {"inner-loop-invariant-betas",
     R"(# beta1, beta2 of the sampled roll rate loop (Table 2: 1400, 29000) at T = 1 ms, W = 300:
# the errors from the basin box stay inside the bound (certified) or a validated trajectory
# leaves it (falsified); D = 100 because b = 1/I is not exactly b0 (certify/
# inner_loop_invariant_condition.h)
scenario = "paper-sim"
conditions = ["inner-loop-invariant"]
attitude_axes = ["roll"]
max_depth = 24
resolution = 64
[parameters]
"attitude.roll.beta1" = [700.0, 2800.0]
"attitude.roll.beta2" = [10000.0, 60000.0]
[values]
"inner_loop_invariant.f_bound" = 100.0
)"},
    {"inner-loop-invariant-period",
     R"(# T and delta1 of the sampled roll rate loop at Table 2's gains, W = 300 (the paper: T = 1 ms
# in simulation, 2 ms in the experiment, where the linear part has an eigenvalue -1.294).
# Resolution 16 so that the run ends (about 30 s): the engine decides a box only when T is
# within about 0.1 % (README), so at any map resolution this preset is undecided but at points.
scenario = "paper-sim"
conditions = ["inner-loop-invariant"]
attitude_axes = ["roll"]
max_depth = 24
resolution = 16
[parameters]
"scenario.sample_period_s" = [0.0005, 0.0025]
"attitude.roll.delta1" = [0.002, 0.02]
[values]
"inner_loop_invariant.f_bound" = 100.0
)"},
};

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

std::string location(const std::string& source, const toml::node& node) {
  const auto& r = node.source();
  const std::string path = r.path ? std::string(*r.path) : source;
  if (path.rfind("--set", 0) == 0) return path;
  return path + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

/// Most ranged scenario keys whose box corners (2^n scenarios) are validated: a box has a few
/// dimensions (the presets 2 or 3); beyond this the ends of each range are still validated.
constexpr std::size_t kMaxCornerCheckedKeys = 12;

const std::set<std::string> kTopKeys = {"scenario",      "scenario_set",       "conditions",
                                        "attitude_axes", "position_axis",      "max_depth",
                                        "resolution",    "parameters",         "values",
                                        "reference",     "min_relative_width", "performance"};

class ConfigReader {
 public:
  explicit ConfigReader(std::string source) : source_(std::move(source)) {}

  GainRegionOptions read(toml::table& file) {
    for (const auto& [k, node] : file) {
      const std::string key(k.str());
      if (kTopKeys.count(key) == 0) {
        std::string known;
        for (const auto& t : kTopKeys) known += (known.empty() ? "" : ", ") + t;
        fail(node, key, "unknown key (known: " + known + ")");
      }
    }
    GainRegionOptions o;
    o.source = source_;
    std::string scenario_name = "paper-sim";
    std::vector<std::string> scenario_set;
    if (const auto* n = file.get("scenario")) scenario_name = string(*n, "scenario");
    if (const auto* n = file.get("scenario_set")) scenario_set = strings(*n, "scenario_set");
    Scenario scenario;
    try {
      scenario = load_scenario(scenario_name, scenario_set);
    } catch (const InvalidInput& e) {
      const toml::node* n = file.get("scenario");
      throw GainRegionConfigError((n ? location(source_, *n) + ": " : source_ + ": ") +
                                  "scenario: " + e.what());
    }
    o.values = scenario_numbers(scenario);
    o.paper_values = {scenario_numbers(paper_sim_scenario()),
                      scenario_numbers(paper_experiment_scenario())};
    if (const auto* n = file.get("conditions")) o.conditions = strings(*n, "conditions");
    if (o.conditions.empty()) {
      const toml::node* n = file.get("conditions");
      std::string known;
      for (const auto& c : condition_names()) known += (known.empty() ? "" : ", ") + c;
      throw GainRegionConfigError((n ? location(source_, *n) : source_) +
                                  ": conditions: none given (known: " + known + ")");
    }
    for (const auto& c : o.conditions) {
      for (const auto& [key, value] : condition_defaults(c)) o.values[key] = value;
    }
    if (const auto* n = file.get("attitude_axes"))
      o.settings.attitude_axes = strings(*n, "attitude_axes");
    if (const auto* n = file.get("position_axis"))
      o.settings.position_axis = string(*n, "position_axis");
    if (const auto* n = file.get("max_depth")) o.max_depth = positive_int(*n, "max_depth");
    if (const auto* n = file.get("resolution")) o.resolution = positive_int(*n, "resolution");
    if (const auto* n = file.get("min_relative_width")) {
      o.min_relative_width = number(*n, "min_relative_width");
      if (!(o.min_relative_width > 0.0 && o.min_relative_width <= 1.0)) {
        fail(*n, "min_relative_width",
             "value " + format_number(o.min_relative_width) + " must be in (0, 1]");
      }
    }
    const auto known_value = [&](const std::string& key) { return o.values.count(key) > 0; };
    if (const auto* n = file.get("parameters")) {
      const auto* t = table(*n, "parameters");
      for (const auto& [k, node] : *t) {
        const std::string key(k.str());
        const std::string full = "parameters." + key;
        if (!known_value(key)) fail(node, full, unknown_parameter(key, o));
        const auto* arr = node.as_array();
        if (arr == nullptr || arr->size() != 2) fail(node, full, "expected [min, max]");
        const double lo = number(*arr->get(0), full + "[0]");
        const double hi = number(*arr->get(1), full + "[1]");
        if (!(lo < hi)) {
          fail(node, full,
               "range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "] is empty or inverted (need min < max)");
        }
        o.parameters.push_back({key, "", lo, hi});
      }
    }
    if (o.parameters.empty()) {
      throw GainRegionConfigError(source_ + ": parameters: no ranges given");
    }
    read_performance(file, scenario, o);
    if (const auto* n = file.get("values")) {
      for (const auto& [k, node] : *table(*n, "values")) {
        const std::string key(k.str());
        if (!known_value(key)) fail(node, "values." + key, unknown_parameter(key, o));
        o.values[key] = number(node, "values." + key);
      }
    }
    if (const auto* n = file.get("reference")) {
      for (const auto& [k, node] : *table(*n, "reference")) {
        const std::string key(k.str());
        if (!known_value(key)) fail(node, "reference." + key, unknown_parameter(key, o));
        o.reference[key] = number(node, "reference." + key);
      }
    }
    check_against_scenario(file, scenario, o);
    try {
      // The scenario keys each condition reads are resolved here, at start-up: a key that
      // scenario/ does not define (renamed, say) fails before any work, naming it.
      const auto numbers = scenario_numbers(scenario);
      for (const auto& name : o.conditions) {
        check_condition_keys(*make_condition(name, o.settings), numbers);
      }
      o.validate();
    } catch (const InvalidInput& e) {
      throw GainRegionConfigError(source_ + ": " + e.what());
    }
    return o;
  }

 private:
  /// The [performance] table (certify/performance.h) and the simulation it runs.
  void read_performance(const toml::table& file, const Scenario& scenario,
                        GainRegionOptions& o) const {
    const bool used =
        std::find(o.conditions.begin(), o.conditions.end(), "performance") != o.conditions.end();
    const toml::node* n = file.get("performance");
    if (n == nullptr && !used) return;
    if (n != nullptr && !used) {
      fail(*n, "performance", "given, but \"performance\" is not in conditions");
    }
    if (n == nullptr) {
      throw GainRegionConfigError(source_ +
                                  ": performance: the condition needs a [performance] table "
                                  "with metric and bound");
    }
    const auto* t = table(*n, "performance");
    const std::set<std::string> keys = {"metric", "bound", "direction", "samples_per_axis",
                                        "max_simulations"};
    for (const auto& [k, node] : *t) {
      if (keys.count(std::string(k.str())) == 0) {
        fail(node, "performance." + std::string(k.str()),
             "unknown key (known: metric, bound, direction, samples_per_axis, max_simulations)");
      }
    }
    PerformanceSettings& p = o.settings.performance;
    if (const auto* m = t->get("metric")) {
      p.metric = string(*m, "performance.metric");
      std::string known;
      bool found = false;
      for (const auto& [name, value] : run_metrics(SimulationResult{})) {
        (void)value;
        found = found || name == p.metric;
        known += (known.empty() ? "" : ", ") + name;
      }
      if (!found) {
        fail(*m, "performance.metric",
             "\"" + p.metric + "\" is not a metric of simulate (known: " + known + ")");
      }
    }
    if (const auto* b = t->get("bound")) p.bound = number(*b, "performance.bound");
    if (const auto* d = t->get("direction")) {
      const std::string dir = string(*d, "performance.direction");
      if (dir != "at-most" && dir != "at-least") {
        fail(*d, "performance.direction", "\"" + dir + "\" must be at-most or at-least");
      }
      p.at_most = dir == "at-most";
    }
    if (const auto* v = t->get("samples_per_axis")) {
      p.samples_per_axis = positive_int(*v, "performance.samples_per_axis");
    }
    if (const auto* v = t->get("max_simulations")) {
      p.max_simulations = positive_int(*v, "performance.max_simulations");
    }
    const auto numbers = scenario_numbers(scenario);
    for (const auto& q : o.parameters) {
      if (numbers.count(q.key) == 0) {
        throw GainRegionConfigError(source_ + ": parameters." + q.key +
                                    ": the performance condition does not apply to it (it "
                                    "simulates: give scenario keys)");
      }
      p.keys.push_back(q.key);  // it varies the box's keys, in the box's order
    }
    p.simulate = [scenario](const std::map<std::string, double>& values) {
      Scenario s = scenario;
      for (const auto& [key, value] : values) set_scenario_number(s, key, value);
      SimulationOptions so;
      so.keep_log = false;
      const SimulationResult r = simulate(s, so);
      std::map<std::string, double> out;
      for (const auto& [name, value] : run_metrics(r)) out[name] = value;
      out["diverged"] = r.diverged ? 1.0 : 0.0;
      return out;
    };
  }
  /// Holds the box and the fixed values to the rules of the scenario's own values
  /// (Scenario::validate, the rules of simulate): first the scenario with the config's fixed
  /// values; then each ranged scenario key at each end of its range, the others fixed; then
  /// every corner of the ranged scenario keys (rules that tie two keys). An end may be the
  /// limit of an open rule (0 for β2 > 0: the presets' [0, ...]) when the value one step
  /// inside the range is allowed, since every point of the range but the end itself is; the
  /// corners are taken one step inside for that reason.
  void check_against_scenario(const toml::table& file, const Scenario& scenario,
                              const GainRegionOptions& o) const {
    const auto numbers = scenario_numbers(scenario);
    Scenario fixed = scenario;
    for (const auto& [key, value] : o.values) {
      if (numbers.count(key) > 0) set_scenario_number(fixed, key, value);
    }
    try {
      fixed.validate();
    } catch (const InvalidInput& e) {
      // The [values] entry the message names (Scenario::validate's "<key> = <value>: ..."),
      // else the scenario itself (one of its keys ties to a fixed value).
      const std::string message = e.what();
      if (const auto* values = file.get_as<toml::table>("values")) {
        for (const auto& [k, node] : *values) {
          const std::string key(k.str());
          if (message.rfind(key + " = ", 0) == 0) fail(node, "values." + key, message);
        }
      }
      throw GainRegionConfigError(source_ + ": the fixed values: " + message);
    }
    const toml::table* ranges = file.get_as<toml::table>("parameters");
    std::vector<const ParameterRange*> ranged;  // the box's scenario keys
    for (const auto& p : o.parameters) {
      if (numbers.count(p.key) > 0) ranged.push_back(&p);
    }
    const auto inside = [](double end, double other) { return std::nextafter(end, other); };
    for (const ParameterRange* p : ranged) {
      for (const auto& [end, other] : {std::pair{p->lo, p->hi}, std::pair{p->hi, p->lo}}) {
        Scenario at = fixed;
        set_scenario_number(at, p->key, end);
        try {
          at.validate();
        } catch (const InvalidInput& e) {
          Scenario next = fixed;
          set_scenario_number(next, p->key, inside(end, other));
          try {
            next.validate();
            continue;  // the end is the limit of an open rule
          } catch (const InvalidInput&) {
            const std::string full = "parameters." + p->key;
            const std::string problem = "range [" + format_number(p->lo) + ", " +
                                        format_number(p->hi) +
                                        "] holds values that simulate rejects: " + e.what();
            const toml::node* n = ranges ? ranges->get(p->key) : nullptr;
            if (n != nullptr) fail(*n, full, problem);
            throw GainRegionConfigError(source_ + ": " + full + ": " + problem);
          }
        }
      }
    }
    if (ranged.size() < 2 || ranged.size() > kMaxCornerCheckedKeys) return;
    for (std::size_t corner = 0; corner < (std::size_t(1) << ranged.size()); ++corner) {
      Scenario at = fixed;
      std::string where;
      for (std::size_t j = 0; j < ranged.size(); ++j) {
        const bool high = ((corner >> j) & 1u) != 0;
        const ParameterRange& p = *ranged[j];
        const double v = high ? inside(p.hi, p.lo) : inside(p.lo, p.hi);
        set_scenario_number(at, p.key, v);
        where += (where.empty() ? "" : ", ") + p.key + " = " + (high ? "max " : "min ") +
                 format_number(high ? p.hi : p.lo);
      }
      try {
        at.validate();
      } catch (const InvalidInput& e) {
        throw GainRegionConfigError(source_ + ": parameters: the corner (" + where +
                                    ") of the box holds values that simulate rejects: " + e.what());
      }
    }
  }
  [[noreturn]] void fail(const toml::node& node, const std::string& key,
                         const std::string& problem) const {
    throw GainRegionConfigError(location(source_, node) + ": " + key + ": " + problem);
  }
  static std::string unknown_parameter(const std::string& key, const GainRegionOptions& o) {
    (void)o;
    return "unknown parameter \"" + key +
           "\" (a number key of the scenario, scenarios/README.md, or a key of a condition)";
  }
  std::string string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (s == nullptr) fail(n, key, "expected a string");
    return s->get();
  }
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (a == nullptr) fail(n, key, "expected an array of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(string(*a->get(i), key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  int positive_int(const toml::node& n, const std::string& key) const {
    const auto* v = n.as_integer();
    if (v == nullptr) fail(n, key, "expected an integer");
    if (v->get() < 1 || v->get() > (1 << 20)) fail(n, key, "must be in [1, 1048576]");
    return int(v->get());
  }
  double number(const toml::node& n, const std::string& key) const {
    double v = 0.0;
    if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = n.as_integer()) {
      v = double(i->get());
    } else {
      fail(n, key, "expected a number");
    }
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    return v;
  }
  const toml::table* table(const toml::node& n, const std::string& key) const {
    const auto* t = n.as_table();
    if (t == nullptr) fail(n, key, "expected a table");
    return t;
  }

  std::string source_;
};

/// Applies `key=value` to the parsed file: a top-level key, or `<table>.<entry>` for the tables
/// parameters, values and reference (whose entries are dotted scenario keys).
void apply_override(toml::table& file, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw GainRegionConfigError("--set " + text + ": expected KEY=VALUE");
  }
  const std::string key = text.substr(0, eq);
  std::string value = text.substr(eq + 1);
  const std::string where = "--set " + text;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view(where));
  } catch (const toml::parse_error&) {
    // Unquoted text (for a string key): read it as a TOML basic string, so that the value
    // still carries its source ("--set ...") for the messages about it.
    std::string quoted = "\"";
    for (const char ch : value) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      if (static_cast<unsigned char>(ch) < 0x20) {
        throw GainRegionConfigError(where + ": cannot read the value");
      }
      quoted += ch;
    }
    quoted += '"';
    try {
      parsed = toml::parse("v = " + quoted, std::string_view(where));
    } catch (const toml::parse_error&) {
      throw GainRegionConfigError(where + ": cannot read the value");
    }
  }
  toml::node* v = parsed.get("v");
  const auto dot = key.find('.');
  const std::string head = key.substr(0, dot);
  if (dot != std::string::npos &&
      (head == "parameters" || head == "values" || head == "reference" || head == "performance")) {
    if (!file.contains(head)) file.insert(head, toml::table{});
    auto* t = file.get_as<toml::table>(head);
    if (t == nullptr) throw GainRegionConfigError(where + ": " + head + " is not a table");
    t->insert_or_assign(key.substr(dot + 1), std::move(*v));
    return;
  }
  if (kTopKeys.count(key) == 0 || key == "parameters" || key == "values" || key == "reference" ||
      key == "performance") {
    throw GainRegionConfigError(where + ": " + key +
                                ": unknown key (a top-level key, or parameters.KEY, values.KEY, "
                                "reference.KEY, performance.KEY)");
  }
  file.insert_or_assign(key, std::move(*v));
}

}  // namespace

void check_condition_keys(const Condition& condition,
                          const std::map<std::string, double>& scenario_numbers) {
  const auto defaults = condition_defaults(condition.name());
  for (const auto& in : condition.inputs()) {
    if (in.source == InputSource::kScenario && scenario_numbers.count(in.key) == 0) {
      throw InvalidInput("condition " + condition.name() + " reads the scenario key \"" + in.key +
                         "\", which the scenario does not define (scenarios/README.md lists "
                         "the number keys)");
    }
    if (in.source == InputSource::kCondition && defaults.count(in.key) == 0) {
      throw InvalidInput("condition " + condition.name() + " reads its own key \"" + in.key +
                         "\", which has no default (condition_defaults)");
    }
  }
}

GainRegionOptions parse_gain_region_config(const std::string& toml_text, const std::string& source,
                                           const std::vector<std::string>& overrides) {
  toml::table file;
  try {
    file = toml::parse(std::string_view(toml_text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw GainRegionConfigError(source + ":" + std::to_string(e.source().begin.line) + ":" +
                                std::to_string(e.source().begin.column) +
                                ": malformed TOML: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(file, o);
  return ConfigReader(source).read(file);
}

GainRegionOptions load_gain_region_config(const std::string& path,
                                          const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GainRegionConfigError(path + ": cannot open config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_gain_region_config(text.str(), path, overrides);
}

std::vector<std::string> gain_region_preset_names() {
  std::vector<std::string> out;
  for (const auto& p : kPresets) out.emplace_back(p.name);
  return out;
}

std::string gain_region_preset_text(const std::string& name) {
  for (const auto& p : kPresets) {
    if (name == p.name) return p.text;
  }
  std::string known;
  for (const auto& n : gain_region_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw GainRegionConfigError("preset \"" + name + "\": unknown (known: " + known + ")");
}

GainRegionOptions gain_region_preset(const std::string& name,
                                     const std::vector<std::string>& overrides) {
  GainRegionOptions o =
      parse_gain_region_config(gain_region_preset_text(name), "preset " + name, overrides);
  o.source = "preset " + name;
  return o;
}

}  // namespace qc
