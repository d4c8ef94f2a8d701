// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The project's error types and the one precondition macro (style guide item 5).

#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "quadcert/core/format.h"

namespace qc {

/// Bad input from the user or a caller: a value outside its allowed range, a malformed
/// scenario, an unknown key. The message names the key, the value and the allowed range.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A numerical procedure that could not deliver its result (a solver that failed, an
/// integrator that could not meet its tolerance). Never a log line followed by a result.
class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// A value as messages show it: a double in the shortest form that reads back (-9.81, 0.05).
template <class T>
std::string describe_value(const T& value) {
  if constexpr (std::is_floating_point_v<T>) {
    return format_number(static_cast<double>(value), "nan");
  } else {
    std::ostringstream os;
    os << value;
    return os.str();
  }
}
}  // namespace detail

/// Throws InvalidInput("<key> = <value>: <allowed>") unless `condition` holds.
template <class T>
void require(bool condition, const std::string& key, const T& value, const std::string& allowed) {
  if (!condition) {
    throw InvalidInput(key + " = " + detail::describe_value(value) + ": must be " + allowed);
  }
}

/// Throws InvalidInput unless `value` is finite and strictly positive.
void require_positive(const std::string& key, double value);
/// Throws InvalidInput unless `value` is finite and >= 0.
void require_non_negative(const std::string& key, double value);
/// Throws InvalidInput unless `value` is finite.
void require_finite(const std::string& key, double value);
/// Throws InvalidInput unless lo <= value <= hi and value is finite.
void require_in_range(const std::string& key, double value, double lo, double hi);

}  // namespace qc
