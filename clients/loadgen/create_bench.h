// The create benchmark: `clients` threads, each with its own connection, send durable
// CreateJob calls back to back, each with a unique request_id, for a fixed count per
// client or a fixed time. Every acknowledged call is a job the server committed
// (synchronous=FULL), so throughput here is durable creates per second.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "clients/loadgen/load_stats.h"
#include "rpc/client_channel.h"
#include "sorter/v1/job.pb.h"

namespace sorter::loadgen {

struct CreateBenchOptions {
  rpc::ClientChannelOptions channel;
  int clients = 16;
  int64_t creates_per_client = 0;  // > 0: this many per client
  double seconds = 0;              // > 0 (and no count): as many as fit in this time
  v1::JobSpec spec;                // sent in every request
  std::string request_prefix;      // request_id = <prefix>-c<client>-<n>
  double deadline_seconds = 10;    // per call
};

struct CreateBenchResult {
  int clients = 0;
  int64_t attempted = 0;
  int64_t acknowledged = 0;
  int64_t distinct_ids = 0;        // job ids among the acknowledged (must equal acknowledged)
  std::map<std::string, int64_t> errors;  // by status code name
  std::string first_error;
  double elapsed_seconds = 0;      // first call sent to last answer received
  double per_second = 0;           // acknowledged / elapsed_seconds
  LatencySummary latency;          // of the acknowledged calls
};

// False with a message when the benchmark could not run at all (no connection); call
// errors are counted in the result instead.
bool RunCreateBench(const CreateBenchOptions& options, CreateBenchResult* result, std::string* error);

}  // namespace sorter::loadgen
