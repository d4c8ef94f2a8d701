// SPDX-License-Identifier: MIT
#include "quadcert/report/html.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../support/cli_run.h"
#include "../support/html_check.h"

namespace qc {
namespace {

TEST(Base64Test, EncodesTheRfc4648TestVectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
}

TEST(HtmlTest, EscapesTheFourSpecialCharacters) {
  EXPECT_EQ(html_escape("a<b & \"c\">d"), "a&lt;b &amp; &quot;c&quot;&gt;d");
}

// A file's bytes come back from the data URI; a missing file is said so, not embedded.
TEST(HtmlTest, PngIsEmbeddedAsADataUriOrReportedMissing) {
  test::TempDir dir("qc_html_");
  const std::string bytes("\x89PNG\r\n\x1a\nrest", 12);
  std::ofstream(dir.path() / "x.png", std::ios::binary) << bytes;
  const std::string img = html_png(dir.path() / "x.png", "a <map>");
  EXPECT_EQ(img.rfind("<img alt=\"a &lt;map&gt;\" src=\"data:image/png;base64,", 0), 0u) << img;
  const auto begin = img.find(',') + 1;
  EXPECT_EQ(test::base64_decode(img.substr(begin, img.find('"', begin) - begin)), bytes);
  EXPECT_NE(html_png(dir.path() / "none.png", "x").find("plot not available: none.png"),
            std::string::npos);
}

}  // namespace
}  // namespace qc
