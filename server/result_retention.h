// Retention of what jobs leave on the server's disk (docs/job-lifecycle.md "Retention"):
// a thread that periodically
//  1. removes the result files of jobs that ended more than --result-retention-days ago
//     (a file shared by cache hits goes when the newest job naming it is that old), and
//  2. removes checkpoints older than --checkpoint-retention-hours of jobs that are not
//     RUNNING (a job queued for a retry then starts over; a finished job's checkpoint is
//     removed when it finishes anyway, server/checkpoint_service.h).
// DeleteResults removes one job's files through the same RemoveFile.
//
// The order makes a crash harmless: the store first records the removal (every job
// naming the file gets results_removed_us and loses its result_hash, so neither
// GetResults nor the result cache can hand out the file), then the file goes. A crash
// between the two leaves an unreferenced file, which RemoveUnreferenced deletes at the
// next start-up, before the server serves.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "server/job_events.h"
#include "server/periodic_task.h"
#include "server/stored_bytes.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

class CheckpointServiceImpl;

struct ResultRetentionOptions {
  std::string results_dir;
  int64_t result_ttl_us = 0;      // 0: results stay until DeleteResults
  int64_t checkpoint_ttl_us = 0;  // 0: a checkpoint stays while its job lives
  std::chrono::milliseconds period{600'000};
  int batch = 500;                // files per store query; a pass repeats until none is left
};

class ResultRetention {
 public:
  // Every pointer must outlive the object; `checkpoints` may be null.
  ResultRetention(storage::JobStore* store, StoredBytes* stored, JobEvents* events,
                  CheckpointServiceImpl* checkpoints, ResultRetentionOptions options);
  ~ResultRetention();  // stops the thread
  ResultRetention(const ResultRetention&) = delete;
  ResultRetention& operator=(const ResultRetention&) = delete;

  void Start();  // no thread when both TTLs are 0
  void Stop() { task_.Stop(); }

  // One pass at `now_us`; returns the result files removed.
  int RunOnce(int64_t now_us);
  // Records the removal of `result_file` in the store, then deletes it with its snapshot
  // companions (<stem>.particles.h5 / .xdmf). *job_ids (may be null): the jobs marked.
  Status RemoveFile(const std::string& result_file, int64_t now_us, std::vector<std::string>* job_ids);
  // Start-up, before serving: deletes result files (j*.h5 and companions) that no stored
  // result names. Returns how many.
  int RemoveUnreferenced();

 private:
  storage::JobStore* const store_;
  StoredBytes* const stored_;
  JobEvents* const events_;
  CheckpointServiceImpl* const checkpoints_;
  const ResultRetentionOptions options_;
  PeriodicTask task_;  // last: stopped before the members it uses go
};

}  // namespace sorter::server
