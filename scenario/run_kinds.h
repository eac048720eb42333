// The run kinds, one row each, read by every layer: the scenario compiler (which converter
// compiles a kind, scenario/compile.h), the server (the kinds it accepts, Capabilities, the
// job record's kind) and the worker (its runner table, worker/runners.h, is keyed by these
// rows and tested to cover every kind that runs on a worker). A new kind is a row here, its
// validation, its converter (run_compilers.h), its RunConfig alternative and cost
// (run_config.h, job_cost.cc: std::visit does not compile without it) and its runner.
#pragma once

#include <string>

#include "scenario/run_compilers.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

struct RunKind {
  const char* name;                // job record kind, Capabilities, ListJobs filter
  v1::Scenario::RunCase run_case;  // the Scenario `run` oneof field that selects it
  const char* field;               // that field's name in field paths ("sorting_run")
  bool dem;                        // runs the DEM (its cost counts sphere-steps)
  RunCompiler compile;             // null: no run of its own (a sweep's points are sorting jobs)
};

// Every kind, in Capabilities order.
inline constexpr RunKind kRunKinds[] = {
    {"adjustment", v1::Scenario::kAdjustment, "adjustment", false, &CompileAdjustmentRun},
    {"transport", v1::Scenario::kTransport, "transport", true, &CompileTransportRun},
    {"scene", v1::Scenario::kScene, "scene", true, &CompileSceneRun},
    {"sorting", v1::Scenario::kSortingRun, "sorting_run", true, &CompileSortingRun},
    {"sweep", v1::Scenario::kSweep, "sweep", true, nullptr},
    {"static_repose", v1::Scenario::kStaticRepose, "static_repose", true, &CompileStaticReposeRun},
    {"rotating_drum", v1::Scenario::kRotatingDrum, "rotating_drum", true, &CompileRotatingDrumRun},
    {"plate_impact", v1::Scenario::kPlateImpact, "plate_impact", true, &CompilePlateImpactRun},
    {"calibration", v1::Scenario::kCalibration, "calibration", true, &CompileCalibrationRun},
    {"convergence", v1::Scenario::kConvergence, "convergence", true, &CompileConvergenceRun},
};

// The row of a run case, or null for RUN_NOT_SET (or a case this build does not know).
const RunKind* FindRunKind(v1::Scenario::RunCase run_case);
// The row named `name`, or null.
const RunKind* FindRunKindByName(const std::string& name);

// The kind's name for the scenario's `run`, or "" when none is set.
std::string RunKindOf(const v1::Scenario& scenario);

// "adjustment, transport, ..." for messages.
std::string RunKindNames();

}  // namespace sorter::scenario
