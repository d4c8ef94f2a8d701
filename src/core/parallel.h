// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// The one thread pool of the library: runs independent jobs 0..count-1 on a few threads.
/// Exception-safe: the first exception thrown by a job stops the hand-out of further jobs and
/// is rethrown to the caller after every thread has joined (never std::terminate). Jobs must
/// write only their own result slot, so that results do not depend on the thread count.

#include <functional>

namespace qc {

/// Options of parallel_for.
struct ParallelOptions {
  int threads = 0;  ///< threads to use; 0: std::thread::hardware_concurrency() (at least 1)
  /// Called (serialised, from any thread) after each finished job with (done, count).
  std::function<void(long, long)> progress{};
  /// Polled before each job; returning true stops the hand-out of further jobs (interrupts).
  /// parallel_for then returns normally; the caller knows which slots were filled.
  std::function<bool()> stop_requested{};
};

/// The number of threads parallel_for uses for `count` jobs under `o` (>= 1, <= count when
/// count > 0).
int parallel_thread_count(long count, const ParallelOptions& o);

/// Runs job(i) for every i in [0, count) on parallel_thread_count(count, o) threads (the
/// calling thread is one of them). Returns the number of jobs that ran to completion (count
/// unless stop_requested stopped it). Rethrows the first exception of a job.
long parallel_for(long count, const std::function<void(long)>& job, const ParallelOptions& o = {});

}  // namespace qc
