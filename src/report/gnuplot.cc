// SPDX-License-Identifier: MIT
#include "report/gnuplot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace qc {

namespace fs = std::filesystem;

std::string gnuplot_quote(const fs::path& p) {
  std::string out = "'";
  for (char c : p.string()) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

bool gnuplot_available() {
  const std::string cmd = std::string(QUADCERT_GNUPLOT) + " --version > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

PlotResult render_png(const std::string& script, const fs::path& png_path,
                      const fs::path& workdir) {
  PlotResult result;
  fs::create_directories(png_path.parent_path().empty() ? fs::path(".") : png_path.parent_path());
  const std::string pid = std::to_string(::getpid());
  const fs::path tmp_png =
      png_path.parent_path() / ("." + png_path.filename().string() + ".tmp." + pid);
  const fs::path script_path =
      png_path.parent_path() / ("." + png_path.stem().string() + ".gp.tmp." + pid);
  const fs::path err_path = script_path.string() + ".err";
  std::string text = script;
  const std::string placeholder = "@OUTPUT@";
  for (std::size_t pos; (pos = text.find(placeholder)) != std::string::npos;) {
    text.replace(pos, placeholder.size(), gnuplot_quote(fs::absolute(tmp_png)));
  }
  {
    std::ofstream out(script_path);
    out << text << "\n";
  }
  const std::string cmd = "cd " + gnuplot_quote(fs::absolute(workdir)) + " && " +
                          std::string(QUADCERT_GNUPLOT) + " " +
                          gnuplot_quote(fs::absolute(script_path)) + " > /dev/null 2> " +
                          gnuplot_quote(fs::absolute(err_path));
  const int status = std::system(cmd.c_str());
  std::ifstream err(err_path);
  std::stringstream ss;
  ss << err.rdbuf();
  result.message = ss.str();
  std::error_code ec;
  fs::remove(script_path, ec);
  fs::remove(err_path, ec);
  if (status == 0 && fs::exists(tmp_png) && fs::file_size(tmp_png) > 0) {
    fs::rename(tmp_png, png_path, ec);
    result.rendered = !ec;
    if (ec) result.message = ec.message();
  } else {
    fs::remove(tmp_png, ec);
    if (result.message.empty())
      result.message = "gnuplot exited with status " + std::to_string(status);
  }
  return result;
}

}  // namespace qc
