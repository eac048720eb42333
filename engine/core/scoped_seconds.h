// Adds the wall time of a scope to a running total: the stage timers of a run's step
// profile (steady clock, so a clock change does not show as work).
#pragma once

#include <chrono>

namespace sorter::engine {

class ScopedSeconds {
 public:
  explicit ScopedSeconds(double* total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedSeconds() { *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  ScopedSeconds(const ScopedSeconds&) = delete;
  ScopedSeconds& operator=(const ScopedSeconds&) = delete;

 private:
  double* total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace sorter::engine
