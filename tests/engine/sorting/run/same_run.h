// Bit-for-bit comparison of two sorting runs' fates, nozzle log and rates, for the tests
// that claim a change leaves the results alone (determinism, pruning).
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting::testing {

// Equal, or both NaN (a blocked command's effective window, a particle that never left the belt).
inline bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

inline void ExpectSameRun(const SortingRunResult& a, const SortingRunResult& b) {
  ASSERT_EQ(a.fates.size(), b.fates.size());
  for (size_t k = 0; k < a.fates.size(); ++k) {
    EXPECT_EQ(a.fates[k].particle, b.fates[k].particle);
    EXPECT_EQ(a.fates[k].fate, b.fates[k].fate);
    EXPECT_TRUE(Same(a.fates[k].time, b.fates[k].time));
    EXPECT_TRUE(Same(a.fates[k].edge_velocity, b.fates[k].edge_velocity));
  }
  ASSERT_EQ(a.nozzle_log.size(), b.nozzle_log.size());
  for (size_t k = 0; k < a.nozzle_log.size(); ++k) {
    EXPECT_EQ(a.nozzle_log[k].nozzle, b.nozzle_log[k].nozzle);
    EXPECT_EQ(a.nozzle_log[k].particle, b.nozzle_log[k].particle);
    EXPECT_TRUE(Same(a.nozzle_log[k].requested_start, b.nozzle_log[k].requested_start));
    EXPECT_TRUE(Same(a.nozzle_log[k].effective_start, b.nozzle_log[k].effective_start));
    EXPECT_TRUE(Same(a.nozzle_log[k].effective_end, b.nozzle_log[k].effective_end));
  }
  ASSERT_EQ(a.rates.size(), b.rates.size());
  for (size_t k = 0; k < a.rates.size(); ++k) EXPECT_TRUE(Same(a.rates[k].rate, b.rates[k].rate));
  EXPECT_EQ(a.summary.measured_particle_velocity, b.summary.measured_particle_velocity);
  EXPECT_EQ(a.summary.arrangement.activation_duration, b.summary.arrangement.activation_duration);
}

}  // namespace sorter::engine::sorting::testing
