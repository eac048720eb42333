// A small hub that wakes WatchJob streams when a job changes, so watchers do not poll the
// store. Every state change the server makes (create, lease, heartbeat, complete, fail,
// cancel, lease expiry) calls Notify() after the store committed it.
//
// Protocol for a watcher (no change can be missed):
//   v = Version(id); read the job from the store; send it;
//   WaitForChange(id, v, timeout); v = Version(id); read again; ...
// Because Notify() runs after the commit, a change committed before the read is in the
// read, and one committed after it bumps the version past v and ends the wait.
//
// Versions live in a fixed table of buckets indexed by a hash of the job id, not in a map
// that would grow with every job ever seen. Two jobs can share a bucket; a watcher then
// wakes for the other job's change too, re-reads and finds nothing new: a spurious wake-up
// costs one store read, never a missed change. Each bucket has its own condition
// variable, so a change wakes only the watchers of (roughly) that job.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

namespace sorter::server {

class JobEvents {
 public:
  JobEvents() = default;
  JobEvents(const JobEvents&) = delete;
  JobEvents& operator=(const JobEvents&) = delete;

  // The job changed (or may have): bump its version and wake its watchers.
  void Notify(const std::string& job_id);

  // A counter that increases whenever the job changes (and sometimes when it does not).
  uint64_t Version(const std::string& job_id) const;

  // Blocks until Version(job_id) != seen or the timeout passes; returns whether it changed.
  bool WaitForChange(const std::string& job_id, uint64_t seen, std::chrono::milliseconds timeout);

 private:
  static constexpr size_t kBuckets = 256;
  struct Bucket {
    uint64_t version = 0;
    std::condition_variable changed;
  };
  static size_t BucketOf(const std::string& job_id);

  mutable std::mutex mu_;
  std::array<Bucket, kBuckets> buckets_;  // guarded by mu_
};

}  // namespace sorter::server
