// SPDX-License-Identifier: MIT
#include "quadcert/core/interrupt.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace qc {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(InterruptTest, ARecordedSignalThrowsWithTheConventionalExitStatus) {
  set_interrupt_for_testing(0);
  EXPECT_FALSE(interrupt_requested());
  EXPECT_NO_THROW(throw_if_interrupted());
  set_interrupt_for_testing(SIGINT);
  try {
    throw_if_interrupted();
    ADD_FAILURE() << "no exception";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal_number(), SIGINT);
    EXPECT_EQ(e.exit_status(), 128 + 2);
  }
  set_interrupt_for_testing(SIGTERM);
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  set_interrupt_for_testing(0);
}

TEST(InterruptTest, TheHandlerRecordsTheSignalInsteadOfEndingTheProcess) {
  set_interrupt_for_testing(0);
  install_interrupt_handlers();
  ::raise(SIGTERM);
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  EXPECT_THROW(throw_if_interrupted(), Interrupted);
  set_interrupt_for_testing(0);
}

TEST(InterruptTest, ATemporaryFileIsRemovedWhenAnExceptionLeavesItsScope) {
  const fs::path d = fresh_dir("qc_tmpfile");
  fs::path tmp;
  try {
    TemporaryFile f(d / "out.csv");
    tmp = f.path();
    std::ofstream(f.path()) << "partial";
    EXPECT_TRUE(fs::exists(tmp));
    throw std::runtime_error("stop");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(tmp.empty());
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(d / "out.csv"));
  fs::remove_all(d);
}

TEST(InterruptTest, ACommittedTemporaryFileBecomesItsTarget) {
  const fs::path d = fresh_dir("qc_tmpcommit");
  {
    TemporaryFile f(d / "out.csv");
    EXPECT_EQ(f.path().filename().string().rfind(".out.csv.tmp.", 0), 0u) << f.path();
    std::ofstream(f.path()) << "done";
    f.commit();
  }
  std::ifstream in(d / "out.csv");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "done");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1);
  fs::remove_all(d);
}

TEST(InterruptTest, TwoTemporaryFilesForOneTargetHaveDistinctNames) {
  const fs::path d = fresh_dir("qc_tmptwo");
  TemporaryFile a(d / "x.png");
  TemporaryFile b(d / "x.png");
  EXPECT_NE(a.path(), b.path());
  fs::remove_all(d);
}

TEST(InterruptTest, CleanUpRemovesRegisteredFilesAndStopsRegisteredChildren) {
  const fs::path d = fresh_dir("qc_cleanup");
  const fs::path f = d / ".left.tmp";
  std::ofstream(f) << "x";
  register_temporary_file(f);
  // SIGTERM stays blocked until the child has restored its default action (no race with the
  // clean-up's kill).
  sigset_t term, previous;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, &previous);
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_UNBLOCK, &term, nullptr);
    for (;;) ::pause();  // until SIGTERM ends it
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  ASSERT_GT(child, 0);
  ASSERT_TRUE(register_child_process(child));
  const CleanupReport r = clean_up_after_interrupt();
  EXPECT_EQ(r.stopped_children, 1);
  ASSERT_EQ(r.removed_files.size(), 1u);
  EXPECT_FALSE(fs::exists(f));
  // Reaped: the pid no longer exists.
  EXPECT_EQ(::kill(child, 0), -1);
  EXPECT_EQ(errno, ESRCH);
  fs::remove_all(d);
}

}  // namespace
}  // namespace qc
