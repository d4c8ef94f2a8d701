// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The pieces of the self-contained HTML reports (gain-region's and reach's index.html): text
/// escaped for HTML, and a PNG file as an <img> with a base64 data URI.

#include <filesystem>
#include <string>

namespace qc {

/// RFC 4648 base64 of `bytes`.
std::string base64_encode(const std::string& bytes);

/// `s` with &, <, > and " replaced by their entities.
std::string html_escape(const std::string& s);

/// `<img alt="ALT" src="data:image/png;base64,...">` of the PNG at `png`, or a paragraph saying
/// it could not be read.
std::string html_png(const std::filesystem::path& png, const std::string& alt);

}  // namespace qc
