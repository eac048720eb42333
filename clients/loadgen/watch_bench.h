// The watch benchmark: `watchers` WatchJob streams on one job (spread over `channels`
// connections) from attach to the job's end. For every streamed Job after the first
// (which is the snapshot at attach time, not an update) it measures how late the update
// arrived: local receive time minus the job's update_time. Server and loadgen share the
// clock on loopback, so the difference is the fan-out delay (store commit to client).
#pragma once

#include <cstdint>
#include <string>

#include "clients/loadgen/load_stats.h"
#include "rpc/client_channel.h"
#include "sorter/v1/job.pb.h"

namespace sorter::loadgen {

struct WatchBenchOptions {
  rpc::ClientChannelOptions channel;
  int watchers = 200;
  int channels = 10;             // connections the streams are spread over
  std::string job_id;            // watch this job, or else create one from `spec`
  v1::JobSpec spec;
  std::string request_id;        // of the created job
  bool fresh_seed = true;        // give the created job a seed of its own (no result-cache hit)
  double timeout_seconds = 300;  // per stream
};

struct WatchBenchResult {
  std::string job_id;
  int watchers = 0;
  int streams_ok = 0;            // streams that ended with OK
  int saw_terminal = 0;          // streams whose last Job was in a terminal state
  std::string final_state;       // of the job, as the first watcher saw it last
  int64_t updates = 0;           // streamed Jobs after the first, over all watchers
  int64_t min_updates = 0;       // the fewest updates one watcher received
  int64_t max_updates = 0;
  int64_t early = 0;             // received before their update_time (clock step; counted as 0 late)
  double attach_ms_max = 0;      // longest time from starting a stream to its first Job
  double elapsed_seconds = 0;
  std::string first_error;
  LatencySummary lateness;
};

bool RunWatchBench(const WatchBenchOptions& options, WatchBenchResult* result, std::string* error);

}  // namespace sorter::loadgen
