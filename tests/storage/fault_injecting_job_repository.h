// A JobRepository that passes every call to a real one (the SQLite repository, say) until
// it is told to fail, modelled on LevelDB's FaultInjectionTestEnv: the tests of
// storage/job_lifecycle.h make a call fail at each of its writes, at its commit, or at any
// call, and check that the store is as it was before. A fault is a Status::IoError whose
// message names it (fault()), so a test can tell the injected error from any other.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "storage/job_repository.h"

namespace sorter::storage::test_util {

class FaultInjectingJobRepository final : public JobRepository {
 public:
  explicit FaultInjectingJobRepository(std::unique_ptr<JobRepository> base);

  // One fault at a time; setting one clears the previous. n counts from the moment it is set.
  // The n-th write (Insert or Update; n >= 1) fails without reaching the base repository.
  void FailNthWrite(int64_t n);
  // The next transaction whose body succeeds fails at its end, so the base repository
  // rolls back everything the body wrote: a commit that did not make it to disk.
  void FailNextCommit();
  // After n more calls of any method (n >= 0), every call fails: a disk that went away.
  void FailEveryCallAfter(int64_t n);
  void Clear();

  // The last fault injected (OK if none since construction).
  Status fault() const;
  // Since construction: every call, and the writes (Insert, Update) among them.
  int64_t calls() const;
  int64_t writes() const;

  Status InTransaction(const std::function<Status()>& body) override;
  Status Insert(const JobRecord& row, int64_t* seq) override;
  Status Update(const JobRecord& row) override;
  Status FindById(const std::string& id, StoredJob* out, bool* found) override;
  Status FindByRequestId(const std::string& tenant, const std::string& request_id, StoredJob* out,
                         bool* found) override;
  Status FindNewestSucceeded(const std::string& tenant, const std::string& result_hash, StoredJob* out,
                             bool* found) override;
  Status FindNextLeasable(int64_t now_us, const std::vector<std::string>& excluded_tenants, StoredJob* out,
                          bool* found) override;
  Status ListLapsedLeases(int64_t now_us, std::vector<StoredJob>* out) override;
  Status ListPastWallLimit(int64_t default_max_wall_us, int64_t now_us, std::vector<StoredJob>* out) override;
  Status ListChildren(const std::string& parent_id, std::vector<StoredJob>* out) override;
  Status ListFinishableParentIds(std::vector<std::string>* ids) override;
  Status ListPage(const ListFilter& filter, int limit, std::vector<StoredJob>* out) override;
  Status ListByResultFile(const std::string& result_file, std::vector<StoredJob>* out) override;
  Status ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) override;
  Status CountOpenChildren(const std::string& parent_id, int64_t* open) override;
  Status CountQueuedNonParents(const std::string& tenant, int64_t* count) override;
  Status CountRunningNonParentsByTenant(std::map<std::string, int64_t>* out) override;
  Status CountByState(std::map<JobState, int64_t>* out) override;

 private:
  enum class Mode { kNone, kNthWrite, kNextCommit, kEveryCallAfter };

  void Arm(Mode mode, int64_t remaining);
  // Counts the call and returns the fault it meets, if any.
  Status Enter(const char* method, bool is_write);
  // Whether the commit of a transaction whose body succeeded fails now (and if so, the fault).
  Status CommitFault();

  std::unique_ptr<JobRepository> base_;
  mutable std::mutex mu_;
  Mode mode_ = Mode::kNone;
  int64_t remaining_ = 0;  // writes or calls before the fault
  int64_t calls_ = 0;
  int64_t writes_ = 0;
  Status fault_;
};

}  // namespace sorter::storage::test_util
