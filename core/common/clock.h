#pragma once

#include <chrono>

namespace semroad {

/// Wall seconds from `start` to now, on the monotonic clock (stage and per-frame timings).
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace semroad
