// SPDX-License-Identifier: MIT
#include "quadcert/core/interrupt.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>

namespace qc {

namespace {

namespace fs = std::filesystem;

// Process-wide by nature: a signal reaches the process, not an object. Only lock-free atomics
// are touched by the handler.
std::atomic<int> g_signal{0};
std::array<std::atomic<pid_t>, kMaxChildProcesses> g_children{};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

std::mutex g_files_mutex;
std::set<fs::path>& temporary_files() {
  static std::set<fs::path> files;
  return files;
}

/// Temporary files that a TemporaryFile destructor removed after a signal had arrived: the
/// unwinding of qc::Interrupted removes them before clean_up_after_interrupt() runs, which
/// reports them with the ones it removes itself.
std::vector<fs::path>& removed_while_interrupted() {
  static std::vector<fs::path> files;
  return files;
}

/// Longest wait of test_hold() [s]: a test that forgets to send its signal still ends.
constexpr double kTestHoldMaxS = 60.0;
/// Poll period of test_hold() [ms].
constexpr int kTestHoldPollMs = 10;

extern "C" void on_interrupt_signal(int signal_number) {
  int expected = 0;
  if (!g_signal.compare_exchange_strong(expected, signal_number)) {
    // A second signal: the user insists; stop now (async-signal-safe).
    _exit(128 + signal_number);
  }
  for (auto& slot : g_children) {
    const pid_t pid = slot.load();
    if (pid > 0) ::kill(pid, SIGTERM);
  }
}

std::string signal_name(int s) {
  if (s == SIGINT) return "SIGINT";
  if (s == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(s);
}

}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error("interrupted by " + signal_name(signal_number)), signal_(signal_number) {}

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waitpid and sleeps return EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() noexcept { return g_signal.load(); }

bool interrupt_requested() noexcept { return g_signal.load() != 0; }

void throw_if_interrupted() {
  const int s = g_signal.load();
  if (s != 0) throw Interrupted(s);
}

void set_interrupt_for_testing(int signal_number) noexcept { g_signal.store(signal_number); }

void register_temporary_file(const fs::path& path) {
  std::lock_guard<std::mutex> lock(g_files_mutex);
  temporary_files().insert(path);
}

void unregister_temporary_file(const fs::path& path) {
  std::lock_guard<std::mutex> lock(g_files_mutex);
  temporary_files().erase(path);
}

bool register_child_process(pid_t pid) noexcept {
  for (auto& slot : g_children) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) {
      // A signal that arrived before the registration has not stopped this child.
      if (interrupt_requested()) ::kill(pid, SIGTERM);
      return true;
    }
  }
  return false;
}

void unregister_child_process(pid_t pid) noexcept {
  for (auto& slot : g_children) {
    pid_t expected = pid;
    slot.compare_exchange_strong(expected, 0);
  }
}

CleanupReport clean_up_after_interrupt() {
  CleanupReport report;
  for (auto& slot : g_children) {
    const pid_t pid = slot.exchange(0);
    if (pid <= 0) continue;
    ::kill(pid, SIGTERM);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ++report.stopped_children;
  }
  std::set<fs::path> files;
  {
    std::lock_guard<std::mutex> lock(g_files_mutex);
    files.swap(temporary_files());
    report.removed_files.swap(removed_while_interrupted());
  }
  for (const auto& f : files) {
    std::error_code ec;
    if (fs::remove(f, ec)) report.removed_files.push_back(f);
  }
  return report;
}

TemporaryFile::TemporaryFile(const fs::path& target) : target_(target) {
  const fs::path dir = target.parent_path();
  const std::string stem = "." + target.filename().string() + ".tmp." + std::to_string(::getpid());
  path_ = dir / stem;
  std::lock_guard<std::mutex> lock(g_files_mutex);
  for (int n = 1; temporary_files().count(path_) > 0; ++n) {
    path_ = dir / (stem + "." + std::to_string(n));
  }
  temporary_files().insert(path_);
}

TemporaryFile::~TemporaryFile() {
  bool removed = false;
  if (!committed_) {
    std::error_code ec;
    removed = fs::remove(path_, ec);
  }
  std::lock_guard<std::mutex> lock(g_files_mutex);
  temporary_files().erase(path_);
  if (removed && interrupt_requested()) removed_while_interrupted().push_back(path_);
}

void TemporaryFile::commit() {
  std::error_code ec;
  fs::rename(path_, target_, ec);
  if (ec) {
    throw std::runtime_error("cannot rename " + path_.string() + " to " + target_.string() + ": " +
                             ec.message());
  }
  committed_ = true;
}

bool test_hold_requested(const char* point) {
  const char* hold = std::getenv("QUADCERT_TEST_HOLD");
  return hold != nullptr && std::strcmp(hold, point) == 0;
}

void test_hold(const char* point, const std::string& detail) {
  static std::atomic<bool> held{false};
  if (!test_hold_requested(point) || held.exchange(true)) return;
  std::cerr << "quadcert: test hold at " << point << (detail.empty() ? "" : " ") << detail
            << std::endl;
  const auto start = std::chrono::steady_clock::now();
  while (!interrupt_requested() &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
             kTestHoldMaxS) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kTestHoldPollMs));
  }
}

}  // namespace qc
