// Jobs as text: `get`, `list`, the end of `watch`.
#pragma once

#include <google/protobuf/repeated_ptr_field.h>
#include <google/protobuf/timestamp.pb.h>

#include <string>

#include "sorter/v1/job.pb.h"

namespace sorter::cli {

bool IsTerminal(v1::JobState state);

// "SUCCEEDED" for JOB_STATE_SUCCEEDED.
std::string ShortStateName(v1::JobState state);

// "simulating" for JOB_STAGE_SIMULATING, "writing results", ...
std::string StageLabel(v1::JobStage stage);

// "2024-05-01T12:00:03Z" (UTC, whole seconds); "-" when unset.
std::string FormatTimestamp(const google::protobuf::Timestamp& t);

// Run time of a finished job: end - start, or end - create when it never started.
double JobDurationSeconds(const v1::Job& job);

// "job <id> JOB_STATE_SUCCEEDED in 4.2 s", for a failed job followed by
// ": <ERROR_CODE_NAME>: <message>".
std::string FormatFinalLine(const v1::Job& job);

// "label: value" lines for `get`.
std::string FormatJobDetails(const v1::Job& job);

// One row per job: id, state, kind, progress %, created, label. "no jobs" when empty.
std::string FormatJobTable(const google::protobuf::RepeatedPtrField<v1::Job>& jobs);

// `--format csv` of list, get and submit: a header, then one line per job with id, state,
// run_kind, stage, progress (fraction), create_time, start_time, end_time (RFC 3339, empty
// when unset), label, result_file, error (the message).
std::string FormatJobsCsv(const google::protobuf::RepeatedPtrField<v1::Job>& jobs);

}  // namespace sorter::cli
