// The engine's run config of each run kind, as one type: what the scenario compiler
// (scenario/compile.h) makes of a scenario and what a worker's runner takes.
#pragma once

#include <variant>

#include "engine/adjust/adjustment_study.h"
#include "engine/dem/scene/scene_run.h"
#include "engine/dem/transport/transport_study.h"
#include "engine/runs/convergence/convergence_config.h"
#include "engine/sorting/run/sorting_config.h"
#include "scenario/calibration_convert.h"

namespace sorter::scenario {

// One alternative per run kind that runs on a worker; a sweep compiles to no config of its
// own (its points are sorting jobs, compiled one by one when they run).
using RunConfig =
    std::variant<std::monostate, engine::AdjustmentStudyConfig, engine::dem::TransportStudyConfig,
                 engine::dem::SceneRunConfig, engine::sorting::SortingRunConfig, engine::dem::StaticReposeConfig,
                 engine::dem::RotatingDrumConfig, engine::dem::PlateImpactConfig, CalibrationJobConfig,
                 engine::convergence::ConvergenceConfig>;

}  // namespace sorter::scenario
