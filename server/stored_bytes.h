// What each tenant keeps on the server's disk, for the max_stored_bytes quota
// (proto/sorter/v1/auth.proto; docs/job-lifecycle.md "Retention"): the bytes of its result
// files in the results folder and of its uploaded assets.
//
// Result files are indexed in memory, file -> (tenant, bytes): loaded once at start-up from
// the store (JobStore::ListStoredResults, the files no job has had removed) and kept
// current by the hooks that create and remove files (a finished job, a finished sweep,
// retention, DeleteResults), so that CreateJob reads a number instead of walking a folder.
// A file shared by cache hits is one entry: the tenant pays for it once. Asset bytes are
// summed from the tenant's asset folder when asked (uploads are few and large).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::server {

class AssetStore;

class StoredBytes {
 public:
  StoredBytes(std::string results_dir, const AssetStore* assets) : results_dir_(std::move(results_dir)), assets_(assets) {}

  // Indexes every result file the store says is stored (files missing on disk count 0).
  Status Load(storage::JobStore* store);
  // A job ended: indexes its result file if it has one and it is not indexed yet.
  void AddJob(const storage::JobRecord& job);
  // The file was removed.
  void Remove(const std::string& result_file);

  int64_t ResultBytes(const std::string& tenant) const;
  int64_t AssetBytes(const std::string& tenant) const;

 private:
  struct Entry {
    std::string tenant;
    int64_t bytes = 0;
  };
  void AddLocked(const std::string& file, const std::string& tenant);

  const std::string results_dir_;
  const AssetStore* const assets_;
  mutable std::mutex mu_;
  std::map<std::string, Entry> files_;            // guarded by mu_
  std::map<std::string, int64_t> tenant_bytes_;   // guarded by mu_
};

}  // namespace sorter::server
