// sorter.v1.Scenario (run kind `convergence`, convergence.proto) <-> engine::convergence::
// ConvergenceConfig. Absent fields take the engine structs' defaults.
//
// Reuse, not copies, of the other kinds' mappings: flight_2d becomes an adjustment study
// (scenario_convert.h) whose work-precision study holds the subject's ladder; ejection and
// sorting map their `base` as the sorting run it is (sorting_convert.h); collision maps its
// contact law through dem_settings_convert.h.
#pragma once

#include <string>

#include "engine/runs/convergence/convergence_config.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// threads = 0 in a sorting base stays 0 (the caller picks the worker's cores).
bool ToConvergenceConfig(const v1::Scenario& scenario, engine::convergence::ConvergenceConfig* out,
                         std::string* error);

// The scenario with the subject's defaults spelled out (ladders, scalars, the sorting
// base's every field), for the result file.
v1::Scenario FromConvergenceConfig(const engine::convergence::ConvergenceConfig& config, const v1::Scenario& original);

}  // namespace sorter::scenario
