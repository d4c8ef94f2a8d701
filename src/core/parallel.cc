// SPDX-License-Identifier: MIT
#include "quadcert/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace qc {

int parallel_thread_count(long count, const ParallelOptions& o) {
  long threads =
      o.threads > 0 ? o.threads : long(std::max(1u, std::thread::hardware_concurrency()));
  if (count > 0) threads = std::min(threads, count);
  return int(std::max(1L, threads));
}

long parallel_for(long count, const std::function<void(long)>& job, const ParallelOptions& o) {
  if (count <= 0) return 0;
  std::atomic<long> next{0};
  std::atomic<long> done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;  // guards failure and progress
  const auto worker = [&] {
    try {
      while (!stop.load()) {
        if (o.stop_requested && o.stop_requested()) {
          stop = true;
          break;
        }
        const long i = next.fetch_add(1);
        if (i >= count) break;
        job(i);
        const long d = done.fetch_add(1) + 1;
        if (o.progress) {
          std::lock_guard<std::mutex> lock(mutex);
          o.progress(d, count);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  const int n = parallel_thread_count(count, o);
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(n - 1));
  try {
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  } catch (...) {  // could not start a thread: run with the ones that started
    stop = false;
  }
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return done.load();
}

}  // namespace qc
