// Translation between the job store's records and the API (sorter.v1.Job), plus the two
// pieces of ListJobs syntax that clients see: page tokens and filters. Kept apart from the
// service classes so that both services render a job the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sorter/v1/job.pb.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

// Renders a stored job. The spec bytes parse as a v1::JobSpec (a record that does not is
// Corruption); timestamps that are 0 in the store (not yet started/ended) stay unset;
// `error` is set for FAILED and DEAD_LETTER jobs and for a QUEUED retry whose last run
// failed, with the google.rpc code of the stored Status code, except that a job stopped
// at its wall-time limit reports DEADLINE_EXCEEDED (Status has no such code; the store
// records the stop in stop_reason). not_before is set while QUEUED with a not_before.
// Stage: QUEUED jobs report JOB_STAGE_QUEUED (a re-queued job keeps its old stage in the
// store), RUNNING jobs the stage their worker reported, terminal jobs JOB_STAGE_DONE.
Status ToApiJob(const storage::JobRecord& record, v1::Job* out);

// The result-cache key of a job (docs/job-lifecycle.md): lowercase hex SHA-256 over the
// engine version and the deterministic serialization of the scenario. Everything that
// determines the result is in the scenario (seed included); priority, label, request_id
// and max_wall_seconds are JobSpec/request fields and do not enter. Deterministic
// serialization is stable within a build; a protobuf upgrade that changed the encoding
// would only cost cache misses.
std::string ResultCacheKey(const v1::Scenario& scenario, const std::string& engine_version);

// Metrics of a job's terminal transition (ServerMetrics::ObserveJobDuration): only for
// jobs that ran (a first lease, start_time_us > 0), with the wall time from the first
// lease to the end. Call after the store committed the transition.
void ObserveJobEnd(const storage::JobRecord& record);

// "jobs/<id>" -> "<id>"; anything else is returned unchanged. Clients may pass either the
// id or the resource name.
std::string JobIdFromName(const std::string& id_or_name);

// Page tokens are opaque to clients: "c" + the hex of the last seq of the page. Decoding
// an empty token gives 0 (the first page); a malformed one is INVALID_ARGUMENT naming
// page_token.
std::string EncodePageToken(int64_t after_seq);
Status DecodePageToken(const std::string& token, int64_t* after_seq);

// A parsed ListJobs filter. Grammar (keys and values case-insensitive):
//   filter := "" | clause { " AND " clause }
//   clause := "state=" STATE | "kind=" KIND
//   STATE  := QUEUED | RUNNING | SUCCEEDED | FAILED | CANCELLED | DEAD_LETTER, optionally
//             "JOB_STATE_"-prefixed
//   KIND   := a supported run kind ("adjustment")
// Each key at most once. Anything else is INVALID_ARGUMENT naming `filter` and the grammar.
struct JobFilter {
  std::optional<storage::JobState> state;
  std::string kind;  // empty = all
};
Status ParseJobFilter(const std::string& filter, JobFilter* out);

}  // namespace sorter::server
