// SPDX-License-Identifier: MIT
#include "quadcert/scenario/toml_reader.h"

namespace qc {

std::string toml_location(const std::string& source, const toml::source_region& region) {
  return source + ":" + std::to_string(region.begin.line) + ":" +
         std::to_string(region.begin.column);
}

std::string describe_toml_type(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    case toml::node_type::array:
      return "an array of " + std::to_string(node.as_array()->size());
    case toml::node_type::table:
      return "a table";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::optional<double> toml_number(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::optional<std::int64_t> toml_integer(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) {
    const double v = f->get();
    // [-2^63, 2^63): the doubles whose conversion to int64_t is defined.
    if (!(v >= -9223372036854775808.0 && v < 9223372036854775808.0)) return std::nullopt;
  }
  return node.value<std::int64_t>();
}

std::string at_origin(const InvalidInput& e, const TomlOrigins& origins,
                      const std::string& source) {
  const std::string message = e.what();
  const std::string key = message.substr(0, message.find(" = "));
  auto it = origins.find(key);
  if (it == origins.end() && !key.empty() && key.back() == ']') {
    it = origins.find(key.substr(0, key.rfind('[')));
  }
  return (it == origins.end() ? source : it->second) + ": " + message;
}

}  // namespace qc
