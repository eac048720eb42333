// The cost estimate of a scenario in a test: the estimate, with a test failure when the
// scenario does not compile.
#pragma once

#include <gtest/gtest.h>

#include "scenario/job_cost.h"

namespace sorter::scenario {

inline JobCost CostOf(const v1::Scenario& s) {
  JobCost cost;
  const Status st = EstimateJobCost(s, &cost);
  EXPECT_TRUE(st.ok()) << st.ToString();
  return cost;
}

}  // namespace sorter::scenario
