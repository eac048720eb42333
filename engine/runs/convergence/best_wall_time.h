// Best-of-N wall time of one ladder rung: the minimum is the least disturbed by other
// load on the machine (the adjustment study's work-precision table times the same way).
#pragma once

#include <algorithm>
#include <chrono>
#include <limits>

namespace sorter::engine::convergence {

// Calls run() max(1, repeats) times; returns the shortest wall time in seconds.
template <class Run>
double BestWallTime(int repeats, Run run) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace sorter::engine::convergence
