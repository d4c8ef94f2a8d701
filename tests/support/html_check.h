// SPDX-License-Identifier: MIT
// Checks of the self-contained HTML reports (gain-region's and reach's index.html): the
// embedded PNGs decode, and headless Chromium loads every image.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace qc::test {

/// Inverse of base64_encode (RFC 4648), for checking the embedded images.
inline std::string base64_decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned value = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    const auto pos = alphabet.find(c);
    if (pos == std::string::npos) return "";
    value = (value << 6) | unsigned(pos);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += char((value >> bits) & 0xff);
    }
  }
  return out;
}

/// The number of `data:image/png;base64` images in `html`, each checked to decode to a PNG.
inline int embedded_png_count(const std::string& html) {
  const std::string prefix = "src=\"data:image/png;base64,";
  int images = 0;
  for (auto pos = html.find(prefix); pos != std::string::npos; pos = html.find(prefix, pos + 1)) {
    const auto begin = pos + prefix.size();
    const std::string png = base64_decode(html.substr(begin, html.find('"', begin) - begin));
    EXPECT_GE(png.size(), 8u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    ++images;
  }
  return images;
}

/// True when a chromium program can be run.
inline bool chromium_available() {
  return std::system("command -v chromium > /dev/null 2>&1") == 0;
}

/// The flags of a headless Chromium run with its profile under `dir`.
inline std::string chromium_flags(const std::filesystem::path& dir) {
  return "--headless --no-sandbox --disable-gpu --disable-background-networking "
         "--disable-component-update --disable-sync --no-first-run --user-data-dir='" +
         (dir / "chromium-profile").string() + "'";
}

/// Loads a copy of `html` in headless Chromium (files under `dir`) with a script that sets the
/// title to "loaded K of N" once the page has loaded (K images decoded with a size); returns
/// the dumped DOM ("" when Chromium failed).
inline std::string chromium_dom_after_load(const std::string& html,
                                           const std::filesystem::path& dir) {
  std::string probe = html;
  probe.replace(probe.rfind("</body>"), 7,
                "<script>window.addEventListener('load',()=>{const i=[...document.images];"
                "document.title='loaded '+i.filter(x=>x.complete&&x.naturalWidth>0).length+' of '"
                "+i.length;});</script></body>");
  std::ofstream(dir / "probe.html") << probe;
  const std::string dump = "timeout 60 chromium " + chromium_flags(dir) + " --dump-dom 'file://" +
                           (dir / "probe.html").string() + "' > '" + (dir / "dom.html").string() +
                           "' 2> /dev/null";
  if (std::system(dump.c_str()) != 0) return "";
  std::ifstream in(dir / "dom.html");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace qc::test
