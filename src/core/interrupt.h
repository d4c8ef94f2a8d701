// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// Interrupts (SIGINT, SIGTERM) and what must be cleaned on the way out.
///
/// The signal handler only records the signal in a lock-free atomic and sends SIGTERM to the
/// registered child processes (both async-signal-safe); a second signal ends the process at
/// once with _exit(128 + signal). Long loops poll interrupt_requested() (qc::simulate's sample
/// loop, the job loops of lyapunov-check and estimator-bench, the CSV writer, the wait for
/// gnuplot) and call throw_if_interrupted() at safe points, which throws qc::Interrupted. The
/// program's main() catches it, calls clean_up_after_interrupt() (removes the registered
/// temporary files, stops and reaps the registered children) and exits with 128 + signal
/// (130 for SIGINT, 143 for SIGTERM).

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace qc {

/// Thrown at a safe point once SIGINT or SIGTERM has been received.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  int signal_number() const noexcept { return signal_; }
  /// The conventional exit status of a program stopped by the signal: 128 + signal number.
  int exit_status() const noexcept { return 128 + signal_; }

 private:
  int signal_;
};

/// Installs the handler for SIGINT and SIGTERM (without SA_RESTART, so that blocking waits
/// return EINTR). Call once, early in main().
void install_interrupt_handlers();

/// The signal received (SIGINT or SIGTERM), 0 when none. Async-signal-safe.
int interrupt_signal() noexcept;
/// True once a signal has been received.
bool interrupt_requested() noexcept;
/// Throws qc::Interrupted when a signal has been received.
void throw_if_interrupted();

/// Tests of the library: record `signal_number` as if it had been received (0 clears it).
void set_interrupt_for_testing(int signal_number) noexcept;

/// A temporary file to remove if the run is interrupted (see TemporaryFile).
void register_temporary_file(const std::filesystem::path& path);
void unregister_temporary_file(const std::filesystem::path& path);

/// A child process to stop (SIGTERM) when a signal arrives. At most kMaxChildProcesses at a
/// time; returns false when the table is full (the caller then waits for it uninterruptibly).
inline constexpr int kMaxChildProcesses = 16;
bool register_child_process(pid_t pid) noexcept;
void unregister_child_process(pid_t pid) noexcept;

/// What clean_up_after_interrupt() did.
struct CleanupReport {
  /// Temporary files removed: by this call, and by the TemporaryFile destructors that ran
  /// after the signal (while qc::Interrupted unwound the stack).
  std::vector<std::filesystem::path> removed_files;
  int stopped_children = 0;  ///< child processes stopped and reaped
};
/// Removes every registered temporary file and stops (SIGTERM, then reaps) every registered
/// child. Called by main() on the way out of an interrupted run; never from the handler.
CleanupReport clean_up_after_interrupt();

/// A file written under a temporary name and renamed into place when complete. Registered
/// for clean-up while it exists; the destructor removes it unless commit() renamed it, so an
/// exception (an interrupt included) never leaves it behind.
class TemporaryFile {
 public:
  /// The temporary name of `target`: `.NAME.tmp.PID[.N]` in the same folder (N > 0 when the
  /// process uses several at once for the same target).
  explicit TemporaryFile(const std::filesystem::path& target);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary file to the target. Throws std::runtime_error naming both paths.
  void commit();

 private:
  std::filesystem::path target_, path_;
  bool committed_ = false;
};

/// Test hook for the interrupt tests: when the environment variable QUADCERT_TEST_HOLD equals
/// `point` ("csv": inside the trajectory CSV write; "plot": while gnuplot runs), the first
/// call prints "quadcert: test hold at POINT DETAIL" on stderr and waits (at most 60 s) until a
/// signal arrives. Without the variable it does nothing.
bool test_hold_requested(const char* point);
void test_hold(const char* point, const std::string& detail = "");

}  // namespace qc
