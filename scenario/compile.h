// The scenario compiler's entry (DESIGN.md §6): a scenario is checked, compiled into the
// engine's run config of its kind and priced in one call, by the server when a job is
// created and by the worker (and sorter-sim) before it runs. Both therefore refuse the same
// scenarios with the same field-path messages, and the config the worker runs is the one
// whose cost the server's quotas saw.
//
// The steps, in order:
//  1. validation (scenario_validation.h): every violation, joined, INVALID_ARGUMENT;
//  2. the kind's row (run_kinds.h) and its converter (run_compilers.h) into a RunConfig;
//  3. the cost of that config (job_cost.h; a sweep: the sum over its points).
#pragma once

#include <string>

#include "scenario/asset_policy.h"
#include "scenario/job_cost.h"
#include "scenario/run_config.h"
#include "scenario/run_kinds.h"
#include "sorter/v1/scenario.pb.h"
#include "sorter/v1/sorter_service.pb.h"
#include "storage/status.h"

namespace sorter::scenario {

struct CompiledScenario {
  const RunKind* kind = nullptr;  // its row of kRunKinds
  RunConfig config;               // empty for a sweep (its points compile when they run)
  JobCost cost;
};

struct CompileOptions {
  // Where the scenario sits in what the caller received, the prefix of every field path:
  // "spec.scenario" for a job, "scenario" for sorter-sim's file.
  std::string path = "spec.scenario";
  // Which files it may name and whether they are read (asset_policy.h).
  AssetPolicy assets;
};

// The cost of one compiled run (job_cost.cc; the empty alternative costs nothing).
JobCost CostOfRun(const RunConfig& config);

Status CompileScenario(const v1::Scenario& scenario, const CompileOptions& options, CompiledScenario* out);

// The server's call: the whole request checked (request_id, the spec's own fields and the
// scenario, all violations in one message), then compiled under `assets` without reading
// any file (the worker reads meshes and fields) and priced.
Status CompileCreateJobRequest(const v1::CreateJobRequest& request, const AssetPolicy& assets,
                               CompiledScenario* out);

}  // namespace sorter::scenario
