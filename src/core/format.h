// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The one number formatter and the one shell quoting of the library, for messages, tables and
/// replay commands (JSON numbers are written by nlohmann-json, which also round-trips).

#include <string>

namespace qc {

/// The shortest decimal form that reads back to the same double (std::to_chars): 0.05, -9.81,
/// 1e-06, 1400. NaN gives `nan_text` (default "n/a"), ±infinity "inf" / "-inf".
std::string format_number(double value, const char* nan_text = "n/a");

/// `value` rounded to `significant` significant digits, for human-readable tables (%g style).
std::string format_significant(double value, int significant, const char* nan_text = "n/a");

/// A word the POSIX shell reads back as `word`: unchanged when it is made only of safe
/// characters [A-Za-z0-9_./:=,+@%-], otherwise single-quoted with embedded ' as '\''.
std::string shell_quote(const std::string& word);

}  // namespace qc
