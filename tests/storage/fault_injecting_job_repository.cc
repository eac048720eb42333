#include "tests/storage/fault_injecting_job_repository.h"

#include <utility>

namespace sorter::storage::test_util {

FaultInjectingJobRepository::FaultInjectingJobRepository(std::unique_ptr<JobRepository> base)
    : base_(std::move(base)) {}

void FaultInjectingJobRepository::FailNthWrite(int64_t n) { Arm(Mode::kNthWrite, n); }
void FaultInjectingJobRepository::FailNextCommit() { Arm(Mode::kNextCommit, 0); }
void FaultInjectingJobRepository::FailEveryCallAfter(int64_t n) { Arm(Mode::kEveryCallAfter, n); }
void FaultInjectingJobRepository::Clear() { Arm(Mode::kNone, 0); }

void FaultInjectingJobRepository::Arm(Mode mode, int64_t remaining) {
  std::lock_guard lock(mu_);
  mode_ = mode;
  remaining_ = remaining;
}

Status FaultInjectingJobRepository::fault() const {
  std::lock_guard lock(mu_);
  return fault_;
}

int64_t FaultInjectingJobRepository::calls() const {
  std::lock_guard lock(mu_);
  return calls_;
}

int64_t FaultInjectingJobRepository::writes() const {
  std::lock_guard lock(mu_);
  return writes_;
}

Status FaultInjectingJobRepository::Enter(const char* method, bool is_write) {
  std::lock_guard lock(mu_);
  ++calls_;
  if (is_write) ++writes_;
  if (mode_ == Mode::kNthWrite && is_write && --remaining_ == 0) {
    mode_ = Mode::kNone;
    fault_ = Status::IoError(std::string("fault injection: write ") + std::to_string(writes_) + " (" + method +
                             ") failed");
    return fault_;
  }
  if (mode_ == Mode::kEveryCallAfter) {
    if (remaining_ > 0) {
      --remaining_;
    } else {
      fault_ = Status::IoError(std::string("fault injection: call ") + std::to_string(calls_) + " (" + method +
                               ") failed: every call fails");
      return fault_;
    }
  }
  return Status::Ok();
}

Status FaultInjectingJobRepository::CommitFault() {
  std::lock_guard lock(mu_);
  if (mode_ != Mode::kNextCommit) return Status::Ok();
  mode_ = Mode::kNone;
  fault_ = Status::IoError("fault injection: commit failed");
  return fault_;
}

Status FaultInjectingJobRepository::InTransaction(const std::function<Status()>& body) {
  if (Status s = Enter("InTransaction", false); !s.ok()) return s;
  return base_->InTransaction([&]() -> Status {
    if (Status s = body(); !s.ok()) return s;
    return CommitFault();
  });
}

Status FaultInjectingJobRepository::Insert(const JobRecord& row, int64_t* seq) {
  if (Status s = Enter("Insert", true); !s.ok()) return s;
  return base_->Insert(row, seq);
}

Status FaultInjectingJobRepository::Update(const JobRecord& row) {
  if (Status s = Enter("Update", true); !s.ok()) return s;
  return base_->Update(row);
}

Status FaultInjectingJobRepository::FindById(const std::string& id, StoredJob* out, bool* found) {
  if (Status s = Enter("FindById", false); !s.ok()) return s;
  return base_->FindById(id, out, found);
}

Status FaultInjectingJobRepository::FindByRequestId(const std::string& tenant, const std::string& request_id,
                                                    StoredJob* out, bool* found) {
  if (Status s = Enter("FindByRequestId", false); !s.ok()) return s;
  return base_->FindByRequestId(tenant, request_id, out, found);
}

Status FaultInjectingJobRepository::FindNewestSucceeded(const std::string& tenant, const std::string& result_hash,
                                                        StoredJob* out, bool* found) {
  if (Status s = Enter("FindNewestSucceeded", false); !s.ok()) return s;
  return base_->FindNewestSucceeded(tenant, result_hash, out, found);
}

Status FaultInjectingJobRepository::FindNextLeasable(int64_t now_us, const std::vector<std::string>& excluded_tenants,
                                                     StoredJob* out, bool* found) {
  if (Status s = Enter("FindNextLeasable", false); !s.ok()) return s;
  return base_->FindNextLeasable(now_us, excluded_tenants, out, found);
}

Status FaultInjectingJobRepository::ListLapsedLeases(int64_t now_us, std::vector<StoredJob>* out) {
  if (Status s = Enter("ListLapsedLeases", false); !s.ok()) return s;
  return base_->ListLapsedLeases(now_us, out);
}

Status FaultInjectingJobRepository::ListPastWallLimit(int64_t default_max_wall_us, int64_t now_us,
                                                      std::vector<StoredJob>* out) {
  if (Status s = Enter("ListPastWallLimit", false); !s.ok()) return s;
  return base_->ListPastWallLimit(default_max_wall_us, now_us, out);
}

Status FaultInjectingJobRepository::ListChildren(const std::string& parent_id, std::vector<StoredJob>* out) {
  if (Status s = Enter("ListChildren", false); !s.ok()) return s;
  return base_->ListChildren(parent_id, out);
}

Status FaultInjectingJobRepository::ListFinishableParentIds(std::vector<std::string>* ids) {
  if (Status s = Enter("ListFinishableParentIds", false); !s.ok()) return s;
  return base_->ListFinishableParentIds(ids);
}

Status FaultInjectingJobRepository::ListPage(const ListFilter& filter, int limit, std::vector<StoredJob>* out) {
  if (Status s = Enter("ListPage", false); !s.ok()) return s;
  return base_->ListPage(filter, limit, out);
}

Status FaultInjectingJobRepository::CountOpenChildren(const std::string& parent_id, int64_t* open) {
  if (Status s = Enter("CountOpenChildren", false); !s.ok()) return s;
  return base_->CountOpenChildren(parent_id, open);
}

Status FaultInjectingJobRepository::CountQueuedNonParents(const std::string& tenant, int64_t* count) {
  if (Status s = Enter("CountQueuedNonParents", false); !s.ok()) return s;
  return base_->CountQueuedNonParents(tenant, count);
}

Status FaultInjectingJobRepository::CountRunningNonParentsByTenant(std::map<std::string, int64_t>* out) {
  if (Status s = Enter("CountRunningNonParentsByTenant", false); !s.ok()) return s;
  return base_->CountRunningNonParentsByTenant(out);
}

Status FaultInjectingJobRepository::ListByResultFile(const std::string& result_file, std::vector<StoredJob>* out) {
  if (Status s = Enter("ListByResultFile", false); !s.ok()) return s;
  return base_->ListByResultFile(result_file, out);
}

Status FaultInjectingJobRepository::ListStoredResults(int64_t ended_before_us, int limit,
                                                      std::vector<StoredResult>* out) {
  if (Status s = Enter("ListStoredResults", false); !s.ok()) return s;
  return base_->ListStoredResults(ended_before_us, limit, out);
}

Status FaultInjectingJobRepository::CountByState(std::map<JobState, int64_t>* out) {
  if (Status s = Enter("CountByState", false); !s.ok()) return s;
  return base_->CountByState(out);
}

}  // namespace sorter::storage::test_util
