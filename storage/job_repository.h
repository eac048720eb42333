// JobRepository: row-level access to the stored jobs, with no lifecycle policy in it.
//
// The job lifecycle (storage/job_lifecycle.h) decides every transition; a repository only
// stores and finds rows, so that the policy can be tested over a repository that fails on
// purpose (tests/storage/fault_injecting_job_repository.h) and the SQL stays about storage.
// What a repository must guarantee:
//  - InTransaction runs `body` as one atomic unit: when it returns OK every write the body
//    made is durable; when the body or the commit fails, none of them happened and the
//    error is returned unchanged. Bodies of concurrent callers never interleave. A body
//    must not call InTransaction again.
//  - Insert and Update are writes and belong inside a body; reads may run anywhere (outside
//    a body each read is its own snapshot).
//  - Rows are JobRecords as stored. A parent's stored progress is never changed (it never
//    heartbeats); StoredJob::open_children is the count the lifecycle derives it from.
//  - Each query is one read of the store, never a scan of rows by the caller: a SQL
//    implementation answers leasing, counting and paging from its indexes, never by
//    reading every row.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::storage {

struct StoredJob {
  JobRecord record;
  // A parent (child_count > 0): its children in QUEUED or RUNNING, counted by the same read
  // as the row so that both describe one moment. 0 for any other row.
  int64_t open_children = 0;
};

class JobRepository {
 public:
  virtual ~JobRepository() = default;

  virtual Status InTransaction(const std::function<Status()>& body) = 0;

  // --- writes -------------------------------------------------------------------------
  // Inserts `row` with every field as given but seq, which the store assigns (*seq).
  // AlreadyExists when its id, or its non-empty (tenant, request_id), is taken.
  virtual Status Insert(const JobRecord& row, int64_t* seq) = 0;
  // Replaces the row with row.id: every field that changes over a job's life. Fixed at
  // insert and left alone: seq, tenant, request_id, kind, label, priority, spec,
  // create_time_us, max_wall_us, parent_id, point_index, child_count. (result_hash is
  // written too: retention clears it when the result file goes.)
  // NotFound when there is no such row.
  virtual Status Update(const JobRecord& row) = 0;

  // --- reads of one row (*found says whether there is one) ----------------------------
  virtual Status FindById(const std::string& id, StoredJob* out, bool* found) = 0;
  // `request_id` not empty.
  virtual Status FindByRequestId(const std::string& tenant, const std::string& request_id, StoredJob* out,
                                 bool* found) = 0;
  // The newest (highest seq) SUCCEEDED row of `tenant` that is not a parent, has this
  // non-empty result_hash and a result_file.
  virtual Status FindNewestSucceeded(const std::string& tenant, const std::string& result_hash, StoredJob* out,
                                     bool* found) = 0;
  // The QUEUED row that is not a parent, has not_before_us <= now_us and a tenant outside
  // `excluded_tenants`, first by priority (highest) and then by seq (lowest).
  virtual Status FindNextLeasable(int64_t now_us, const std::vector<std::string>& excluded_tenants, StoredJob* out,
                                  bool* found) = 0;

  // --- reads of several rows, ascending seq unless said otherwise -----------------------
  // RUNNING rows that are not parents with lease_expire_us < now_us.
  virtual Status ListLapsedLeases(int64_t now_us, std::vector<StoredJob>* out) = 0;
  // RUNNING rows that are not parents with attempt_start_us + limit < now_us, where limit
  // is max_wall_us, or default_max_wall_us when that is 0 (a limit of 0: never past it).
  virtual Status ListPastWallLimit(int64_t default_max_wall_us, int64_t now_us, std::vector<StoredJob>* out) = 0;
  // The rows whose parent_id is `parent_id`, by point_index.
  virtual Status ListChildren(const std::string& parent_id, std::vector<StoredJob>* out) = 0;
  // Ids of parents in QUEUED or RUNNING none of whose children is QUEUED or RUNNING.
  virtual Status ListFinishableParentIds(std::vector<std::string>* ids) = 0;
  // Up to `limit` rows of filter.tenant with seq > filter.after_seq matching filter.state,
  // filter.kind and filter.parent_id where set (filter.page_size is not looked at).
  virtual Status ListPage(const ListFilter& filter, int limit, std::vector<StoredJob>* out) = 0;

  // The rows whose result_file is `result_file` (not empty), by seq.
  virtual Status ListByResultFile(const std::string& result_file, std::vector<StoredJob>* out) = 0;
  // JobStore::ListStoredResults: grouped by file over the rows not marked removed.
  virtual Status ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) = 0;

  // --- counts -------------------------------------------------------------------------
  // Children of `parent_id` in QUEUED or RUNNING (the (parent_id, state) index alone).
  virtual Status CountOpenChildren(const std::string& parent_id, int64_t* open) = 0;
  // QUEUED rows of `tenant` that are not parents.
  virtual Status CountQueuedNonParents(const std::string& tenant, int64_t* count) = 0;
  // RUNNING rows that are not parents, by tenant; tenants with none are absent.
  virtual Status CountRunningNonParentsByTenant(std::map<std::string, int64_t>* out) = 0;
  // All rows by state; states with none are absent.
  virtual Status CountByState(std::map<JobState, int64_t>* out) = 0;
};

}  // namespace sorter::storage
