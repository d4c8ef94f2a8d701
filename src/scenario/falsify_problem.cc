// SPDX-License-Identifier: MIT
#include "quadcert/scenario/falsify_problem.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "quadcert/core/error.h"
#include "quadcert/core/format.h"
#include "quadcert/scenario/scenario_toml.h"
#include "quadcert/scenario/toml_reader.h"

namespace qc {

namespace {

using Setter = std::function<void(FalsifyProblem&, double)>;

struct SettingKey {
  const char* key;
  const char* help;
  Setter set;
};

int as_int(const std::string& key, double v) {
  require(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e9, key, v, "an integer");
  return int(v);
}

const std::vector<SettingKey>& setting_table() {
  static const std::vector<SettingKey> t = {
      {"bound", "D, or A per sinusoid",
       [](FalsifyProblem& p, double v) { p.disturbance.bound = v; }},
      {"rate_bound", "R = max |d'| (piecewise-linear)",
       [](FalsifyProblem& p, double v) { p.disturbance.rate_bound = v; }},
      {"pieces", "N (piecewise classes)",
       [](FalsifyProblem& p, double v) { p.disturbance.pieces = as_int("pieces", v); }},
      {"sinusoids", "K (sinusoids)",
       [](FalsifyProblem& p, double v) { p.disturbance.sinusoids = as_int("sinusoids", v); }},
      {"frequency_lo_hz", "F_lo [Hz]",
       [](FalsifyProblem& p, double v) { p.disturbance.frequency_lo_hz = v; }},
      {"frequency_hi_hz", "F_hi [Hz]",
       [](FalsifyProblem& p, double v) { p.disturbance.frequency_hi_hz = v; }},
      {"threshold", "the claim's bound (value above it: counterexample)",
       [](FalsifyProblem& p, double v) { p.threshold = v; }},
      {"horizon_s", "simulated horizon [s] (closed-loop: the scenario's duration_s)",
       [](FalsifyProblem& p, double v) {
         p.error.horizon_s = p.inner.horizon_s = p.closed.scenario.duration_s = v;
       }},
      {"step_s", "error-system RK4 step [s]",
       [](FalsifyProblem& p, double v) { p.error.step_s = v; }},
      {"start_s", "error-system: peak counted from here [s]",
       [](FalsifyProblem& p, double v) { p.error.start_s = v; }},
      {"e1_0", "error-system x~1(0) [m]", [](FalsifyProblem& p, double v) { p.error.e1_0 = v; }},
      {"e2_0", "error-system x~2(0) [m/s]", [](FalsifyProblem& p, double v) { p.error.e2_0 = v; }},
      {"radius", "v1dot: samples with max(|x~1|,|x~2|) >= radius",
       [](FalsifyProblem& p, double v) { p.error.radius = v; }},
      {"gain_m", "position gain m", [](FalsifyProblem& p, double v) { p.error.gains.m = v; }},
      {"gain_n", "position gain n", [](FalsifyProblem& p, double v) { p.error.gains.n = v; }},
      {"gain_k", "position gain k", [](FalsifyProblem& p, double v) { p.error.gains.k = v; }},
      {"gain_l", "position gain l", [](FalsifyProblem& p, double v) { p.error.gains.l = v; }},
      {"sample_period_s", "inner-loop T [s]",
       [](FalsifyProblem& p, double v) { p.inner.sample_period_s = v; }},
      {"settle_s", "inner-loop: objectives counted from here [s]",
       [](FalsifyProblem& p, double v) { p.inner.settle_s = v; }},
      {"b_true", "inner-loop plant gain 1/I",
       [](FalsifyProblem& p, double v) { p.inner.b_true = v; }},
      {"f0", "inner-loop f(0) [rad/s^2]", [](FalsifyProblem& p, double v) { p.inner.f0 = v; }},
      {"v_amplitude", "inner-loop rate reference amplitude [rad/s]",
       [](FalsifyProblem& p, double v) { p.inner.v_amplitude = v; }},
      {"v_frequency_hz", "inner-loop rate reference frequency [Hz]",
       [](FalsifyProblem& p, double v) { p.inner.v_frequency_hz = v; }},
      {"zeta0", "the zeta0 asked of (23) [rad/s]",
       [](FalsifyProblem& p, double v) { p.inner.zeta0 = v; }},
      {"eso_error_component", "peak-eso-error: 1 (|e1|) or 2 (|e2|)",
       [](FalsifyProblem& p, double v) {
         p.inner.eso_error_component = as_int("eso_error_component", v);
       }},
      {"alpha1", "NLSEF alpha1",
       [](FalsifyProblem& p, double v) { p.inner.params.nlsef.alpha1 = v; }},
      {"beta1", "ESO beta1", [](FalsifyProblem& p, double v) { p.inner.params.eso.beta1 = v; }},
      {"beta2", "ESO beta2", [](FalsifyProblem& p, double v) { p.inner.params.eso.beta2 = v; }},
      {"b0", "ESO b0", [](FalsifyProblem& p, double v) { p.inner.params.eso.b0 = v; }},
      {"delta1", "ESO fal breakpoint delta1",
       [](FalsifyProblem& p, double v) { p.inner.params.eso.delta1 = v; }},
  };
  return t;
}

/// The closed-loop keys whose value is text, not a number.
constexpr const char* kChannelsKey = "channels";
constexpr const char* kSpecKey = "spec";
constexpr const char* kSearchPrefix = "search.";

std::string allowed_keys() {
  std::string s;
  for (const auto& k : setting_table()) s += (s.empty() ? "" : ", ") + std::string(k.key);
  return s + ", and for closed-loop channels, spec, search.NAME";
}

/// Applies a closed-loop text setting; false if `key` is not one.
bool apply_text_setting(FalsifyProblem& p, const std::string& key, const std::string& value) {
  const bool text_key = key == kChannelsKey || key == kSpecKey || key.rfind(kSearchPrefix, 0) == 0;
  if (!text_key) return false;
  if (p.system != FalsifySystem::kClosedLoop) {
    throw InvalidInput("--set " + key + "=" + value + ": applies to system closed-loop only");
  }
  if (key == kChannelsKey) {
    p.closed.channels = parse_closed_loop_channels(value);
  } else if (key == kSpecKey) {
    p.closed.spec = parse_threshold_spec(value);
  } else {
    const std::string name = key.substr(std::string(kSearchPrefix).size());
    SearchVariable v = parse_search_variable(name, value, "--set " + key);
    auto& vars = p.closed.variables;
    const auto it = std::find_if(vars.begin(), vars.end(),
                                 [&](const SearchVariable& x) { return x.name == v.name; });
    if (it != vars.end()) {
      *it = v;  // a later setting replaces an earlier one, as for every key
    } else {
      vars.push_back(v);
    }
  }
  return true;
}

double parse_number(const std::string& key, const std::string& text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e) {
    throw InvalidInput("--set " + key + "=" + text + ": the value must be a number");
  }
  return v;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> falsify_setting_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& k : setting_table()) out.emplace_back(k.key, k.help);
  return out;
}

std::pair<std::string, std::string> split_falsify_setting(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InvalidInput("--set " + text + ": expected KEY=VALUE (keys: " + allowed_keys() + ")");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string at_problem_origin(const InvalidInput& e, const FalsifySpec& spec) {
  const std::string message = e.what();
  const std::string set_prefix = "--set ";
  if (message.rfind(set_prefix, 0) == 0) {
    const auto eq = message.find('=');
    const auto colon = message.find(": ", eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos) return message;
    const std::string key = message.substr(set_prefix.size(), eq - set_prefix.size());
    const auto it = spec.origins.find(key);
    if (it == spec.origins.end()) return message;
    return it->second + ": set." + key + " = " + message.substr(eq + 1, colon - eq - 1) +
           message.substr(colon);
  }
  const auto eq = message.find(" = ");
  if (eq == std::string::npos) return message;
  const auto it = spec.origins.find(message.substr(0, eq));
  return it == spec.origins.end() ? message : it->second + ": " + message;
}

namespace {

FalsifyProblem build_problem(const FalsifySpec& spec) {
  if (spec.system.empty())
    throw InvalidInput("system: missing (allowed: error-system, inner-loop, closed-loop)");
  if (spec.objective.empty()) throw InvalidInput("objective: missing");
  if (spec.disturbance_class.empty())
    throw InvalidInput("class: missing (allowed: piecewise-constant, piecewise-linear, sinusoids)");
  FalsifyProblem p;
  p.system = parse_falsify_system(spec.system);
  p.objective = parse_falsify_objective(spec.objective);
  p.disturbance.kind = parse_disturbance_class_kind(spec.disturbance_class);
  const std::string axis = spec.axis.empty() ? falsify_axis_name(p.system, 0) : spec.axis;
  p.axis = parse_falsify_axis(p.system, axis);
  // The scenario gives the gains, T and the plant's b = 1/I of the axis.
  const Scenario sc = load_scenario(spec.scenario.empty() ? "paper-sim" : spec.scenario);
  p.error.gains = sc.position.axis[std::size_t(p.axis)];
  p.inner.params = sc.adrc[std::size_t(p.axis)];
  p.inner.sample_period_s = sc.sample_period_s;
  p.inner.b_true = 1.0 / sc.vehicle.inertia_kg_m2[std::size_t(p.axis)];
  p.closed.scenario = sc;
  p.closed.scenario_name = sc.name;
  for (const auto& setting : spec.settings) {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in the lambda.
    const std::string& key = setting.first;
    const std::string& value = setting.second;
    if (apply_text_setting(p, key, value)) continue;
    const auto& t = setting_table();
    const auto it =
        std::find_if(t.begin(), t.end(), [&](const SettingKey& k) { return key == k.key; });
    if (it == t.end()) {
      throw InvalidInput("--set " + key + "=" + value +
                         ": unknown key (allowed: " + allowed_keys() + ")");
    }
    it->set(p, parse_number(key, value));
  }
  p.validate();
  return p;
}

}  // namespace

FalsifyProblem build_falsify_problem(const FalsifySpec& spec) {
  try {
    return build_problem(spec);
  } catch (const InvalidInput& e) {
    if (spec.origins.empty()) throw;
    throw InvalidInput(at_problem_origin(e, spec));
  }
}

FalsifySpec load_falsify_problem_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open problem file");
  std::ostringstream content;
  content << in.rdbuf();
  const toml::table tbl = parse_toml(content.str(), path);
  // Every message starts with the file, line and column of the key or value it is about.
  const auto at = [&path](const toml::node& n) { return toml_location(path, n.source()); };
  const auto at_key = [&path](const toml::key& k) { return toml_location(path, k.source()); };
  FalsifySpec s;
  const auto str = [&](const char* key, std::string& out) {
    if (const auto* n = tbl.get(key)) {
      const auto v = n->value_exact<std::string>();
      if (!v) {
        throw InvalidInput(at(*n) + ": " + key + ": expected a string, got " +
                           describe_toml_type(*n));
      }
      out = *v;
      s.origins[key] = at(*n);
    }
  };
  for (const auto& [k, node] : tbl) {
    static const char* const kKeys[] = {"system", "axis", "objective", "class", "method",
                                        "budget", "seed", "scenario",  "set"};
    bool known = false;
    for (const char* kk : kKeys) known = known || k.str() == kk;
    if (!known) {
      throw InvalidInput(at_key(k) + ": unknown key '" + std::string(k.str()) +
                         "' (allowed: system, axis, objective, class, method, budget, seed, "
                         "scenario, [set])");
    }
    (void)node;
  }
  str("system", s.system);
  str("axis", s.axis);
  str("objective", s.objective);
  str("class", s.disturbance_class);
  str("method", s.method);
  str("scenario", s.scenario);
  if (const auto* n = tbl.get("budget")) {
    const auto v = toml_integer(*n);
    if (!v) {
      throw InvalidInput(at(*n) + ": budget: expected an integer, got " + describe_toml_type(*n));
    }
    s.budget = long(*v);
    s.origins["budget"] = at(*n);
  }
  if (const auto* n = tbl.get("seed")) {
    const auto v = toml_integer(*n);
    if (!v || *v < 0) {
      throw InvalidInput(at(*n) + ": seed: expected a non-negative integer, got " +
                         (v ? std::to_string(*v) : describe_toml_type(*n)));
    }
    s.seed = std::uint64_t(*v);
    s.origins["seed"] = at(*n);
  }
  if (const auto* n = tbl.get("set")) {
    const auto* t = n->as_table();
    if (t == nullptr) {
      throw InvalidInput(at(*n) + ": set: expected a table, got " + describe_toml_type(*n));
    }
    for (const auto& [k, node] : *t) {
      const std::string key(k.str());
      // channels, spec and search.NAME are text (search.NAME = "LO,HI"); the rest numbers.
      if (const auto* sub = node.as_table(); sub != nullptr && key == "search") {
        for (const auto& [sk, sn] : *sub) {
          const auto text2 = sn.value_exact<std::string>();
          if (!text2) {
            throw InvalidInput(at(sn) + ": set.search." + std::string(sk.str()) +
                               ": expected a string \"LO,HI\", got " + describe_toml_type(sn));
          }
          s.settings.emplace_back(kSearchPrefix + std::string(sk.str()), *text2);
          s.origins[s.settings.back().first] = at(sn);
        }
        continue;
      }
      const bool text_key = key == kChannelsKey || key == kSpecKey;
      const auto& keys = setting_table();
      const bool number_key = std::any_of(keys.begin(), keys.end(),
                                          [&](const SettingKey& sk) { return key == sk.key; });
      if (!text_key && !number_key && key.rfind(kSearchPrefix, 0) != 0) {
        throw InvalidInput(at_key(k) + ": unknown key 'set." + key +
                           "' (allowed: " + allowed_keys() + ")");
      }
      s.origins[key] = at(node);
      if (const auto text = node.value_exact<std::string>()) {  // a number as text is read later
        s.settings.emplace_back(key, *text);
        continue;
      }
      const auto v = toml_number(node);
      if (!v || !number_key) {
        throw InvalidInput(at(node) + ": set." + key + ": expected " +
                           (number_key ? "a number" : "a string") + ", got " +
                           describe_toml_type(node));
      }
      s.settings.emplace_back(key, format_number(*v));
    }
  }
  return s;
}

FalsifySpec merge_falsify_specs(const FalsifySpec& base, const FalsifySpec& over) {
  FalsifySpec m = base;
  // A value the command line gives is no longer the file's: its origin goes.
  const auto pick = [&m](const char* key, std::string& a, const std::string& b) {
    if (b.empty()) return;
    a = b;
    m.origins.erase(key);
  };
  pick("system", m.system, over.system);
  pick("axis", m.axis, over.axis);
  pick("objective", m.objective, over.objective);
  pick("class", m.disturbance_class, over.disturbance_class);
  pick("method", m.method, over.method);
  pick("scenario", m.scenario, over.scenario);
  if (over.budget) {
    m.budget = over.budget;
    m.origins.erase("budget");
  }
  if (over.seed) {
    m.seed = over.seed;
    m.origins.erase("seed");
  }
  for (const auto& [key, value] : over.settings) m.origins.erase(key);
  m.settings.insert(m.settings.end(), over.settings.begin(), over.settings.end());
  return m;
}

}  // namespace qc
