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
#include "storage/status.h"

namespace sorter::server {

// Limits shared with GetCapabilities.
inline constexpr int kMaxMaterials = 16;
inline constexpr int kMaxBeltVelocities = 200;
inline constexpr int kMaxPopulation = 10000;
inline constexpr int kMaxReportedViolations = 20;

// The run kinds this server accepts, in Capabilities order.
inline constexpr const char* kSupportedRunKinds[] = {"adjustment",    "transport",     "scene",
                                                     "sorting",       "sweep",         "static_repose",
                                                     "rotating_drum", "plate_impact",  "calibration",
                                                     "convergence"};

// The run kind named by the scenario's `run` oneof ("adjustment", "transport", "scene",
// "sorting" for `sorting_run`, "sweep", "static_repose", "rotating_drum", "plate_impact",
// "calibration", "convergence"), or "" when unset.
std::string RunKindOf(const v1::Scenario& scenario);

// Checks a job spec; field paths start with "spec.".
Status ValidateJobSpec(const v1::JobSpec& spec);

// ValidateJobSpec plus the request's own fields (request_id).
Status ValidateCreateJobRequest(const v1::CreateJobRequest& request);

}  // namespace sorter::server
