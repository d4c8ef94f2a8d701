// SPDX-License-Identifier: MIT
#include "quadcert/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace qc {
namespace {

TEST(ParallelTest, EveryJobRunsExactlyOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 7}) {
    std::vector<int> runs(1000, 0);
    const long done =
        parallel_for(long(runs.size()), [&](long i) { runs[std::size_t(i)] += 1; }, {threads});
    EXPECT_EQ(done, 1000);
    for (int r : runs) EXPECT_EQ(r, 1);
  }
}

TEST(ParallelTest, AJobsExceptionReachesTheCallerInsteadOfTerminating) {
  // On one thread the hand-out order is the index order: jobs 0..3 run, job 3 throws, and no
  // further job is handed out.
  std::atomic<long> ran{0};
  EXPECT_THROW(parallel_for(10000,
                            [&](long i) {
                              ran++;
                              if (i == 3) throw std::runtime_error("job 3 failed");
                            },
                            {1}),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 4);
  // On two threads the other thread may finish any number of jobs first (the machine decides),
  // but the exception must still reach the caller.
  EXPECT_THROW(parallel_for(10000,
                            [](long i) {
                              if (i == 3) throw std::runtime_error("job 3");
                            },
                            {2}),
               std::runtime_error);
}

TEST(ParallelTest, StopRequestEndsTheHandOutAndReportsHowManyRan) {
  std::atomic<long> ran{0};
  ParallelOptions o;
  o.threads = 1;
  o.stop_requested = [&] { return ran.load() >= 5; };
  EXPECT_EQ(parallel_for(
                100, [&](long) { ran++; }, o),
            5);
}

TEST(ParallelTest, ProgressCountsUpToTheNumberOfJobs) {
  long last = 0;
  ParallelOptions o;
  o.threads = 2;
  o.progress = [&](long done, long count) {
    EXPECT_EQ(count, 50);
    EXPECT_GT(done, last);
    last = done;
  };
  parallel_for(
      50, [](long) {}, o);
  EXPECT_EQ(last, 50);
}

}  // namespace
}  // namespace qc
