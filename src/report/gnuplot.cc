// SPDX-License-Identifier: MIT
#include "quadcert/report/gnuplot.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <vector>

#include "quadcert/core/interrupt.h"
#include "quadcert/report/output_folder.h"

namespace qc {

namespace fs = std::filesystem;

namespace {

/// Exit status of the child when exec failed (the shell's "command not found").
constexpr int kExecFailedStatus = 127;

/// Runs `argv` in `workdir` with stdout to /dev/null and stderr to `stderr_path` ("" : also
/// /dev/null); returns its wait status. The child is registered so that a signal stops it;
/// after a signal this reaps it and throws qc::Interrupted. Throws std::runtime_error when no
/// process can be started.
int run_child(const std::vector<std::string>& argv, const fs::path& workdir,
              const fs::path& stderr_path) {
  throw_if_interrupted();
  // Everything the child needs is prepared before fork(): after it, only async-signal-safe
  // calls (chdir, open, dup2, execv, _exit).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string dir = workdir.empty() ? std::string(".") : workdir.string();
  const std::string err = stderr_path.empty() ? std::string("/dev/null") : stderr_path.string();
  // SIGINT and SIGTERM are blocked across fork(): the child first restores their default
  // action and then unblocks them, so a signal sent to it before exec ends it instead of
  // running the parent's handler in the child.
  sigset_t interrupts, previous;
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &interrupts, &previous);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null_fd = ::open("/dev/null", O_RDWR);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (::chdir(dir.c_str()) != 0 || null_fd < 0 || err_fd < 0) _exit(kExecFailedStatus);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(null_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    ::execvp(args[0], args.data());
    _exit(kExecFailedStatus);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (pid < 0) throw std::runtime_error("cannot start " + argv[0] + ": fork failed");
  const bool registered = register_child_process(pid);
  if (test_hold_requested("plot") && argv.size() > 1 && argv[1] != "--version") {
    test_hold("plot", "(gnuplot pid " + std::to_string(pid) + ")");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) break;
    if (interrupt_requested()) ::kill(pid, SIGTERM);  // also when the table was full
  }
  if (registered) unregister_child_process(pid);
  throw_if_interrupted();
  return status;
}

}  // namespace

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
  try {
    const int status = run_child({QUADCERT_GNUPLOT, "--version"}, ".", "");
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception&) {
    return false;
  }
}

PlotResult render_png(const std::string& script, const fs::path& png_path,
                      const fs::path& workdir) {
  PlotResult result;
  fs::create_directories(png_path.parent_path().empty() ? fs::path(".") : png_path.parent_path());
  // Removed by their destructors on every path out (an interrupt included).
  TemporaryFile tmp_png(png_path);
  TemporaryFile script_file(png_path.parent_path() / (png_path.stem().string() + ".gp"));
  TemporaryFile err_file(png_path.parent_path() / (png_path.stem().string() + ".gp.err"));
  std::string text = script;
  const std::string placeholder = "@OUTPUT@";
  for (std::size_t pos; (pos = text.find(placeholder)) != std::string::npos;) {
    text.replace(pos, placeholder.size(), gnuplot_quote(fs::absolute(tmp_png.path())));
  }
  // The interrupt test keeps gnuplot running long enough to be interrupted.
  if (test_hold_requested("plot")) text = "pause 30\n" + text;
  {
    std::ofstream out(script_file.path());
    out << text << "\n";
  }
  const int status = run_child({QUADCERT_GNUPLOT, fs::absolute(script_file.path()).string()},
                               workdir, fs::absolute(err_file.path()));
  std::ifstream err(err_file.path());
  std::stringstream ss;
  ss << err.rdbuf();
  result.message = ss.str();
  std::error_code ec;
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (ok && fs::exists(tmp_png.path()) && fs::file_size(tmp_png.path(), ec) > 0) {
    try {
      tmp_png.commit();
      result.rendered = true;
      note_output_file(png_path);
    } catch (const std::exception& e) {
      result.message = e.what();
    }
  } else if (result.message.empty()) {
    result.message = WIFEXITED(status)
                         ? "gnuplot exited with status " + std::to_string(WEXITSTATUS(status))
                         : "gnuplot was stopped by signal " + std::to_string(WTERMSIG(status));
  }
  return result;
}

}  // namespace qc
