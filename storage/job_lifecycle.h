// JobLifecycle: the JobStore contract (storage/job_store.h) over any JobRepository. All of
// the job lifecycle's policy lives here (docs/job-lifecycle.md): the transitions and what
// each sets, the fencing-token checks, retries with backoff and the dead letter, wall-time
// stops, cancel and its cascade to a sweep's points, the result cache, the queued and
// running quotas, sweep bookkeeping and a parent's derived progress, and job ids and lease
// tokens. Each mutating call is one JobRepository::InTransaction, so whatever fails in it
// leaves the store as it was; the repository only stores and finds rows.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "storage/job_repository.h"
#include "storage/job_store.h"

namespace sorter::storage {

class JobLifecycle final : public JobStore {
 public:
  explicit JobLifecycle(std::unique_ptr<JobRepository> repository);

  Status Create(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) override;
  Status Get(const std::string& tenant, const std::string& id, JobRecord* out) override;
  Status GetByRequestId(const std::string& tenant, const std::string& request_id, JobRecord* out,
                        bool* found) override;
  Status GetById(const std::string& id, JobRecord* out) override;
  Status List(const ListFilter& filter, ListPage* out) override;
  Status RequestCancel(const std::string& tenant, const std::string& id, int64_t now_us, JobRecord* out) override;
  Status Retry(const std::string& tenant, const std::string& id, int64_t now_us, JobRecord* out) override;

  Status LeaseNext(const std::string& worker_id, int64_t lease_duration_us, int64_t now_us,
                   std::optional<JobRecord>* out, const LeaseLimits& limits) override;
  Status Heartbeat(const std::string& id, const std::string& lease_token, int stage, const JobProgress& progress,
                   int64_t lease_duration_us, int64_t now_us, bool* cancel_requested) override;
  Status Complete(const std::string& id, const std::string& lease_token, const std::string& result_file,
                  int64_t now_us) override;
  Status Fail(const std::string& id, const std::string& lease_token, int error_code, const std::string& message,
              int64_t now_us) override;
  Status FailTransient(const std::string& id, const std::string& lease_token, int error_code,
                       const std::string& message, const RetryPolicy& policy, int64_t now_us,
                       JobState* state) override;
  Status AcknowledgeCancel(const std::string& id, const std::string& lease_token, int64_t now_us) override;
  Status ReclaimExpiredLeases(const RetryPolicy& policy, int64_t now_us, std::vector<JobTransition>* out) override;
  Status StopOverdue(int64_t default_max_wall_us, int64_t now_us, std::vector<std::string>* ids) override;

  Status CreateWithChildren(const NewJob& parent, const std::vector<NewJob>& children, int64_t now_us,
                            JobRecord* out, bool* created) override;
  Status ListChildren(const std::string& parent_id, std::vector<JobRecord>* out) override;
  Status CountOpenChildren(const std::string& parent_id, int64_t* open) override;
  Status FinishParent(const std::string& id, JobState state, int error_code, const std::string& message,
                      const std::string& result_file, int64_t now_us, bool* finished) override;
  Status ListFinishableParents(std::vector<std::string>* ids) override;

  Status ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) override;
  Status MarkResultRemoved(const std::string& result_file, int64_t now_us, std::vector<std::string>* job_ids) override;

  Status CountByState(std::map<JobState, int64_t>* out) override;

 private:
  // A SUCCEEDED job whose result a new job shares.
  struct CacheSource {
    bool found = false;
    std::string origin;  // the job that ran (a hit on a hit points at the first)
    std::string result_file;
  };

  Status CreateInTransaction(const NewJob& job, int64_t now_us, JobRecord* out, bool* created);
  Status CreateWithChildrenInTransaction(const NewJob& parent, const std::vector<NewJob>& children, int64_t now_us,
                                         JobRecord* out, bool* created);
  Status FindRepeatedRequest(const NewJob& job, JobRecord* out, bool* found);
  Status FindCacheSource(const std::string& tenant, const std::string& hash, CacheSource* out);
  Status CheckQueuedQuota(const std::string& tenant, int64_t limit, int64_t adding);
  // Inserts `row` under a fresh id (row->id, row->seq set).
  Status InsertWithNewId(JobRecord* row);
  // The row as the caller sees it (a parent's progress derived).
  Status Load(const std::string& id, JobRecord* out);
  Status LoadOfTenant(const std::string& tenant, const std::string& id, StoredJob* out);
  // The RUNNING row whose lease `lease_token` is, else why not (FailedPrecondition, NotFound).
  Status LoadLeaseHolder(const std::string& id, const std::string& lease_token, JobRecord* out);
  // Heartbeat/Complete/Fail/AcknowledgeCancel: `transition` applied to the lease holder's
  // row in one transaction.
  Status FencedTransition(const std::string& id, const std::string& lease_token,
                          const std::function<void(JobRecord*)>& transition);
  Status CancelSweep(const StoredJob& parent, int64_t now_us);
  Status RetrySweep(const JobRecord& parent, int64_t now_us);
  Status RetryPoint(const JobRecord& point, int64_t now_us);

  std::unique_ptr<JobRepository> repository_;
};

}  // namespace sorter::storage
