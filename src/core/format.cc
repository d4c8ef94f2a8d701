// SPDX-License-Identifier: MIT
#include "quadcert/core/format.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace qc {

std::string format_number(double value, const char* nan_text) {
  if (std::isnan(value)) return nan_text;
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), r.ptr);
}

std::string format_significant(double value, int significant, const char* nan_text) {
  if (std::isnan(value)) return nan_text;
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*g", significant, value);
  return buf.data();
}

std::string shell_quote(const std::string& word) {
  bool safe = !word.empty();
  for (const char c : word) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    std::string("_./:=,+@%-").find(c) != std::string::npos;
    if (!ok) safe = false;
  }
  if (safe) return word;
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

}  // namespace qc
