// The wall clock in the job store's unit. The store takes times from its caller (so that
// storage tests control the clock); the server always passes the real time.
#pragma once

#include <chrono>
#include <cstdint>

namespace sorter::server {

inline int64_t NowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace sorter::server
