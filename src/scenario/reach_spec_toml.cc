// SPDX-License-Identifier: MIT
#include "quadcert/scenario/reach_spec_toml.h"

#include <toml++/toml.h>

#include <fstream>
#include <set>
#include <sstream>

namespace qc {

namespace {

const std::set<std::string> kKeys{"name", "output", "above", "below", "from_s", "to_s", "at_s"};

std::string known_outputs() {
  std::string s;
  for (std::size_t i = 0; i < 12; ++i) {
    s += (i ? ", " : "") + std::string(kArchQuadStateNames[i]) + " (" + kArchQuadStateAliases[i] +
         ")";
  }
  return s;
}

}  // namespace

ReachSpecFile parse_reach_spec(const std::string& text, const std::string& source) {
  const toml::table root = parse_toml<InvalidInput>(text, source);
  ReachSpecFile spec;
  spec.source = source;
  for (const auto& [k, v] : root) {
    if (k.str() != "requirement") {
      throw InvalidInput(toml_location(source, k.source()) + ": unknown key '" +
                         std::string(k.str()) +
                         "' (a specification has only [[requirement]] tables)");
    }
    if (!v.is_array_of_tables()) {
      throw InvalidInput(toml_location(source, v.source()) +
                         ": requirement: expected [[requirement]] tables, got " +
                         describe_toml_type(v));
    }
  }
  const toml::array* reqs = root["requirement"].as_array();
  if (reqs == nullptr || reqs->empty()) {
    throw InvalidInput(source + ": no [[requirement]] table (a specification needs at least one)");
  }
  for (std::size_t i = 0; i < reqs->size(); ++i) {
    const toml::table& t = *reqs->get(i)->as_table();
    const std::string prefix = "requirement[" + std::to_string(i) + "].";
    ReachRequirement q;
    q.name = "requirement-" + std::to_string(i + 1);
    bool has_output = false;
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      const std::string where = toml_location(source, v.source());
      if (!kKeys.count(key)) {
        throw InvalidInput(toml_location(source, k.source()) + ": unknown key '" + prefix + key +
                           "' (known keys: above, at_s, below, from_s, name, output, to_s)");
      }
      spec.origins[prefix + key] = where;
      if (key == "name" || key == "output") {
        if (!v.is_string()) {
          throw InvalidInput(where + ": " + prefix + key + ": expected a string, got " +
                             describe_toml_type(v));
        }
        const std::string value = *v.value<std::string>();
        if (key == "name") {
          q.name = value;
        } else {
          const auto index = arch_quad_state_index(value);
          if (!index) {
            throw InvalidInput(where + ": " + prefix + "output = '" + value +
                               "': not a state (states: " + known_outputs() + ")");
          }
          q.output = *index;
          has_output = true;
        }
        continue;
      }
      const auto number = toml_number(v);
      if (!number) {
        throw InvalidInput(where + ": " + prefix + key + ": expected a number, got " +
                           describe_toml_type(v));
      }
      if (key == "above") q.above = *number;
      if (key == "below") q.below = *number;
      if (key == "from_s") q.from_s = *number;
      if (key == "to_s") q.to_s = *number;
      if (key == "at_s") q.at_s = *number;
    }
    const std::string here = toml_location(source, t.source());
    if (!has_output) throw InvalidInput(here + ": " + prefix + "output: missing (which state?)");
    if (q.at_s && (t.contains("from_s") || t.contains("to_s"))) {
      throw InvalidInput(here + ": " + prefix +
                         "at_s: give either at_s or a window (from_s, to_s)");
    }
    spec.requirements.push_back(q);
  }
  return spec;
}

ReachSpecFile load_reach_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("--spec = '" + path + "': cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_reach_spec(text.str(), path);
}

InvalidInput spec_range_error(const InvalidInput& e, const ReachSpecFile& spec) {
  return InvalidInput(at_origin(e, spec.origins, spec.source));
}

}  // namespace qc
