#pragma once

// Runs independent work items on a fixed number of threads. Results stay byte-identical whatever
// the thread count or scheduling as long as item i only reads shared inputs and writes its own
// outputs (nothing is summed across items here).

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "core/common/check.h"

namespace semroad {

/// Calls `fn(i)` for every i in [0, n) on `threads` threads (the calling one among them), items
/// handed out in order as threads come free. The first exception an item throws is rethrown
/// here once every thread has stopped.
inline void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  SEMROAD_CHECK(threads >= 1) << "threads must be >= 1";
  if (threads == 1 || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;  // stop handing out items
      }
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < std::min(threads, n); ++t) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace semroad
