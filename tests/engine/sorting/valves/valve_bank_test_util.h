// Shared set-up of the valve tests: banks in either mode with the seed's 5 ms lags; lagged
// banks narrow/block overlapping windows unless made with LaggedOverlap::kMerge.
#pragma once

#include <gtest/gtest.h>

#include "engine/sorting/valves/valve_bank.h"

namespace sorter::engine::sorting {

// Rounding of the time arithmetic (a few ulps of 0.1 s) is all that separates a computed
// strength or time from its exact value.
inline constexpr double kTimeTol = 1e-12;

inline ValveBank MakeBank(ValveMode mode, int nozzles = 32, double open_lag = 0.005, double close_lag = 0.005,
                          LaggedOverlap overlap = LaggedOverlap::kNarrow) {
  ValveBankConfig c = DefaultValveBankConfig();
  c.mode = mode;
  c.lagged_overlap = overlap;
  c.nozzle_count = nozzles;
  c.open_lag = open_lag;
  c.close_lag = close_lag;
  ValveBank bank;
  const EngineError e = ValveBank::Build(c, &bank);
  EXPECT_TRUE(e.ok()) << e.message;
  return bank;
}

// A lagged bank that merges overlapping windows (the lagged_overlap = kMerge option) with
// the seed's 5 ms lags.
inline ValveBank MakeMergingLaggedBank(int nozzles = 32) {
  return MakeBank(ValveMode::kLagged, nozzles, 0.005, 0.005, LaggedOverlap::kMerge);
}

}  // namespace sorter::engine::sorting
