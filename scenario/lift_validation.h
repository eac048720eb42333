// The checks of the two fields that set how far the pulse must lift the reject particles above
// the undeflected stream (PHYSICS.md §6): the clearance of the reject container from the
// undeflected paths and the margin of stage O.2 inside the reject opening. Shared by the
// adjustment run (AdjustmentRun) and a sorting run's own optimisation (AdjustmentRunRef).
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// m, [0, 0.1].
void CheckClearance(Checker& c, const std::string& field, double clearance);
// m, [0, l_c / 2), l_c the scenario's reject opening length (or its default): the margin is
// taken off both ends of the opening.
void CheckOpeningMargin(Checker& c, const std::string& field, double margin, const v1::Scenario& scenario);

}  // namespace sorter::scenario
