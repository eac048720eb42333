// The server's clock in the job store's unit (microseconds since the Unix epoch). The
// store takes times from its caller (so that storage tests control the clock); the server
// passes this one.
//
// Leases, backoffs and wall-time limits are durations measured against it, so it must
// not jump: a system clock stepped forward by NTP or an operator would expire every lease
// at once (and one stepped back would keep dead leases alive). It is therefore the system
// time read ONCE, when the process first asks, plus the steady (monotonic) clock's time
// since then. Within a process it never steps; across a restart it re-anchors to the
// system time of that moment, which is when leases are re-judged anyway. Timestamps shown
// to users (create, start, end) drift from the system clock only by what the system clock
// was stepped during the process's life.
#pragma once

#include <chrono>
#include <cstdint>

namespace sorter::server {

inline int64_t NowMicros() {
  using std::chrono::duration_cast;
  using std::chrono::microseconds;
  struct Anchor {
    int64_t system_us;
    std::chrono::steady_clock::time_point steady;
  };
  static const Anchor anchor{
      duration_cast<microseconds>(std::chrono::system_clock::now().time_since_epoch()).count(),
      std::chrono::steady_clock::now()};
  return anchor.system_us + duration_cast<microseconds>(std::chrono::steady_clock::now() - anchor.steady).count();
}

}  // namespace sorter::server
