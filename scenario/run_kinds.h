// The run kinds, one row each, read by every layer: the server (validation dispatch,
// the kinds it accepts, Capabilities, the job record's kind, the cost estimate) and the
// worker (which runner a job takes). A new kind is a row here, its validation, compiler
// and cost, and its runner: not a name spelled again in each file.
#pragma once

#include <string>

#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

struct RunKind {
  const char* name;                // job record kind, Capabilities, ListJobs filter
  v1::Scenario::RunCase run_case;  // the Scenario `run` oneof field that selects it
  const char* field;               // that field's name in field paths ("sorting_run")
  bool dem;                        // runs the DEM (its cost counts sphere-steps)
};

// Every kind, in Capabilities order.
inline constexpr RunKind kRunKinds[] = {
    {"adjustment", v1::Scenario::kAdjustment, "adjustment", false},
    {"transport", v1::Scenario::kTransport, "transport", true},
    {"scene", v1::Scenario::kScene, "scene", true},
    {"sorting", v1::Scenario::kSortingRun, "sorting_run", true},
    {"sweep", v1::Scenario::kSweep, "sweep", true},
    {"static_repose", v1::Scenario::kStaticRepose, "static_repose", true},
    {"rotating_drum", v1::Scenario::kRotatingDrum, "rotating_drum", true},
    {"plate_impact", v1::Scenario::kPlateImpact, "plate_impact", true},
    {"calibration", v1::Scenario::kCalibration, "calibration", true},
    {"convergence", v1::Scenario::kConvergence, "convergence", true},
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
