// Validation of the convergence run kind (scenario.run.convergence, convergence.proto):
// every field's range named by its path, and the ladder rules shared by all subjects:
// between kMinLadderRungs and kMaxLadderRungs rungs, given coarsest first, strictly
// decreasing in the step (strictly increasing in steps_per_contact) - a table whose rows
// run from coarse to fine, each successive order comparing a step with the next finer.
// The sorting and ejection subjects' `base` is checked as the sorting run it is
// (sorting_validation.h), then the subject's own rules on top.
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

inline constexpr int kMinLadderRungs = 3;   // two successive orders at least
inline constexpr int kMaxLadderRungs = 12;  // 2^11 from coarsest to finest at halving: plenty
inline constexpr int kMaxTimingRepeats = 20;

// `path` is the path of the ConvergenceRun, "<scenario path>.convergence".
void CheckConvergence(Checker& c, const std::string& path, const v1::ConvergenceRun& run, const v1::Scenario& scenario);

}  // namespace sorter::scenario
