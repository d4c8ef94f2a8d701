// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The TOML reading machinery shared by the edge's readers (scenario files,
/// scenario/scenario_toml.h, and the estimator-bench configuration, estimators/bench.h): one
/// parse with file:line:column errors, one description of value types, one way to report a
/// range error at the place that set the key.

#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "quadcert/core/error.h"

namespace qc {

/// "<source>:<line>:<column>" of the beginning of `region`.
std::string toml_location(const std::string& source, const toml::source_region& region);

/// "a string", "an integer", "an array of 3", ... for "expected X, got Y" messages.
std::string describe_toml_type(const toml::node& node);

/// A TOML float or integer as a double; nothing for any other type.
std::optional<double> toml_number(const toml::node& node);

/// A TOML integer, or a float with an integral value, as a 64-bit integer (what toml++'s
/// node::value<int64_t>() accepts); nothing for any other value. toml++ 3.3.0's value<int64_t>()
/// converts a float before checking its range, undefined behaviour for |value| >= 2^63
/// (`budget = 1e200`, found by fuzz/falsify_problem_fuzz.cc): such a float is refused first.
std::optional<std::int64_t> toml_integer(const toml::node& node);

/// Parses `text`; a syntax error throws `Error` ("<source>:<line>:<column>: malformed TOML:
/// <description>").
template <class Error = InvalidInput>
toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw Error(toml_location(source, e.source()) +
                ": malformed TOML: " + std::string(e.description()));
  }
}

/// Where each key (dotted, "map.points") was set: "<source>:<line>:<column>".
using TomlOrigins = std::map<std::string, std::string>;

/// The message of `e` (a validate() message "<key> = <value>: <allowed>") prefixed with the
/// place that set the key (origins; for "key[i]" that of "key"), or with `source` when no
/// place is known.
std::string at_origin(const InvalidInput& e, const TomlOrigins& origins, const std::string& source);

}  // namespace qc
