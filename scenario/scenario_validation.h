// Validation of everything a client submits, before anything is queued (DESIGN.md §6:
// "every field range-checked; sizes bounded"). The ranges are the ones documented in the
// comments of proto/sorter/v1/scenario.proto and job.proto; the proto comments are the
// contract, this file enforces it.
//
// Errors are INVALID_ARGUMENT; the message names the field path (as a client spells it,
// starting at the request: "spec.scenario.materials[0].mass_min") and the allowed range,
// e.g. "spec.scenario.adjustment.belt_velocities[3]: must be in (0, 10] m/s, got -1".
// All violations are reported, joined with "; " (at most kMaxReportedViolations of them,
// then "... and N more"), so a user fixes a scenario in one round trip.
//
// Rules that apply throughout:
//  - Optional fields are checked only when present (absent = the documented default);
//    required ones always.
//  - NaN and +-Inf fail every range check (checks are written `!(lo < v && v <= hi)`).
//  - Enum fields must hold a value this build knows: proto3 keeps an unknown number from
//    the wire (e.g. integrator = 7), and it must not reach the worker.
//  - Repeated fields have maximum sizes; an oversized list is reported once, without
//    checking its elements.
#pragma once

#include <string>

#include "sorter/v1/scenario.pb.h"
#include "sorter/v1/sorter_service.pb.h"
#include "scenario/asset_policy.h"
#include "storage/status.h"

namespace sorter::scenario {

// Limits shared with GetCapabilities.
inline constexpr int kMaxMaterials = 16;
inline constexpr int kMaxBeltVelocities = 200;
inline constexpr int kMaxPopulation = 10000;
inline constexpr int kMaxReportedViolations = 20;

// Checks a job spec; field paths start with "spec.". Server paths the scenario names
// (meshes, fields) must pass `assets` (asset_policy.h; the default refuses every path).
Status ValidateJobSpec(const v1::JobSpec& spec, const AssetPolicy& assets = AssetPolicy{});

// A scenario on its own (sorter-sim's file, a worker's job); field paths start with `path`.
Status ValidateScenario(const v1::Scenario& scenario, const std::string& path,
                        const AssetPolicy& assets = AssetPolicy{});

// ValidateJobSpec plus the request's own fields (request_id).
Status ValidateCreateJobRequest(const v1::CreateJobRequest& request, const AssetPolicy& assets = AssetPolicy{});

}  // namespace sorter::scenario
