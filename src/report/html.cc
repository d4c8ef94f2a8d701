// SPDX-License-Identifier: MIT
#include "report/html.h"

#include <fstream>
#include <sstream>

#include "report/gain_region_report.h"

namespace qc {

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string html_png(const std::filesystem::path& png, const std::string& alt) {
  std::ifstream in(png, std::ios::binary);
  if (!in) return "<p>plot not available: " + html_escape(png.filename().string()) + "</p>\n";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return "<img alt=\"" + html_escape(alt) + "\" src=\"data:image/png;base64," +
         base64_encode(bytes.str()) + "\">\n";
}

}  // namespace qc
