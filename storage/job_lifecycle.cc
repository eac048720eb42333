#include "storage/job_lifecycle.h"

#include <sys/random.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>

namespace sorter::storage {

bool IsTerminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled ||
         s == JobState::kDeadLetter;
}

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued: return "QUEUED";
    case JobState::kRunning: return "RUNNING";
    case JobState::kSucceeded: return "SUCCEEDED";
    case JobState::kFailed: return "FAILED";
    case JobState::kCancelled: return "CANCELLED";
    case JobState::kDeadLetter: return "DEAD_LETTER";
  }
  return "UNKNOWN";
}

int64_t RetryBackoffMicros(const RetryPolicy& policy, int n) {
  if (n < 1 || policy.backoff_base_us <= 0 || policy.max_backoff_us <= 0) return 0;
  int64_t delay = policy.backoff_base_us;
  for (int i = 1; i < n && delay < policy.max_backoff_us; ++i) {
    delay = delay > std::numeric_limits<int64_t>::max() / 2 ? std::numeric_limits<int64_t>::max() : delay * 2;
  }
  return std::min(delay, policy.max_backoff_us);
}

Status JobStore::ExpireLeases(int64_t now_us, std::vector<std::string>* expired_ids) {
  std::vector<JobTransition> transitions;
  Status s = ReclaimExpiredLeases(RetryPolicy{}, now_us, &transitions);
  if (expired_ids != nullptr) {
    expired_ids->clear();
    for (JobTransition& t : transitions) expired_ids->push_back(std::move(t.id));
  }
  return s;
}

namespace {

// sorter.v1.JobStage values the store sets itself.
constexpr int kStageQueued = 1;
constexpr int kStagePreparing = 2;  // a freshly leased job, until the worker's first heartbeat
constexpr int kStageRunning = 3;    // a sweep whose first point was leased
constexpr int kStageDone = 5;
constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;
// The Status code recorded for a lost worker and for a wall-time stop (DEADLINE_EXCEEDED
// has no Status code; grpc_status.h maps it to Unavailable, and the API reports a
// wall-time failure as DEADLINE_EXCEEDED from stop_reason).
constexpr int kLostCode = static_cast<int>(Status::Code::kUnavailable);
// A 64-bit id collision is astronomically unlikely but cheap to survive.
constexpr int kIdAttempts = 4;

// `bytes` bytes from the kernel's CSPRNG (getrandom(2)) as 2*bytes lowercase hex digits.
// Job ids and lease tokens come from here: a lease token is a fencing token and a job id
// the handle of a job, so neither may be guessable from others seen before, which the
// outputs of a seeded PRNG (mt19937_64: 312 of them) would be.
Status RandomHex(size_t bytes, std::string* out) {
  unsigned char buf[64];
  if (bytes > sizeof buf) return Status::Internal("RandomHex: at most 64 bytes at a time");
  size_t filled = 0;
  while (filled < bytes) {
    // Blocks only until the kernel's pool is initialised at boot; short reads and EINTR
    // (a signal while blocked there) are retried.
    const ssize_t n = getrandom(buf + filled, bytes - filled, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::Internal(std::string("getrandom: ") + std::strerror(errno));
    }
    filled += static_cast<size_t>(n);
  }
  static constexpr char kDigits[] = "0123456789abcdef";
  out->clear();
  out->reserve(2 * bytes);
  for (size_t i = 0; i < bytes; ++i) {
    out->push_back(kDigits[buf[i] >> 4]);
    out->push_back(kDigits[buf[i] & 0xf]);
  }
  return Status::Ok();
}

// Seconds for messages: "90", "1.5", "0.25".
std::string SecondsText(int64_t us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(us) * 1e-6);
  return buf;
}

Status NotFound(const std::string& id) { return Status::NotFound("job " + id + " not found"); }

Status NoToken(const std::string& id) {
  // A parent holds no lease and its token is empty: an empty token must never match.
  return Status::FailedPrecondition("lease on job " + id + " is not held (no token)");
}

// What the store itself requires of a new row (the server validates the API fields).
Status CheckNewJob(const NewJob& job, const std::string& what) {
  if (job.max_wall_us < 0) {
    return Status::InvalidArgument(what + "max_wall_us must be >= 0, got " + std::to_string(job.max_wall_us));
  }
  if (job.max_queued_jobs < 0) return Status::InvalidArgument(what + "max_queued_jobs must be >= 0");
  return Status::Ok();
}

// The record a caller sees. A parent reports no progress of its own (it never
// heartbeats): its progress is its children's, so it can never disagree with them.
JobRecord Visible(StoredJob stored) {
  JobRecord r = std::move(stored.record);
  if (r.child_count > 0) {
    const int64_t done = r.child_count - stored.open_children;
    r.progress.step_index = done;
    r.progress.step_count = r.child_count;
    r.progress.fraction = static_cast<double>(done) / r.child_count;
    r.progress.detail = std::to_string(done) + "/" + std::to_string(r.child_count) + " points done";
    r.progress.eta_seconds = -1.0;
  }
  return r;
}

// --- transitions: what each one sets on a row ---------------------------------------------

JobRecord NewRow(const NewJob& job, int64_t now_us, const std::string& parent_id, int point_index, int child_count) {
  JobRecord r;
  r.tenant = job.tenant;
  r.request_id = job.request_id;
  r.kind = job.kind;
  r.label = job.label;
  r.priority = job.priority;
  r.spec = job.spec;
  r.state = JobState::kQueued;
  r.create_time_us = now_us;
  r.update_time_us = now_us;
  r.parent_id = parent_id;
  r.point_index = point_index;
  r.child_count = child_count;
  r.max_wall_us = job.max_wall_us;
  r.result_hash = job.result_hash;
  return r;
}

// A cache hit is created finished: it never ran, so it has no start time and no attempt.
void FinishAsCacheHit(JobRecord* r, const std::string& origin, const std::string& result_file, int64_t now_us) {
  r->state = JobState::kSucceeded;
  r->stage = kStageDone;
  r->progress.fraction = 1;
  r->result_file = result_file;
  r->cached_from = origin;
  r->end_time_us = now_us;
  r->update_time_us = now_us;
}

// A new attempt starts from scratch, so the previous attempt's progress is dropped. The
// error of the previous attempt stays (the last error of a job that fails again).
void StartAttempt(JobRecord* r, const std::string& worker_id, const std::string& token, int64_t lease_expire_us,
                  int64_t now_us) {
  r->state = JobState::kRunning;
  r->worker_id = worker_id;
  r->lease_token = token;
  r->lease_expire_us = lease_expire_us;
  r->attempts += 1;
  if (r->start_time_us == 0) r->start_time_us = now_us;
  r->attempt_start_us = now_us;
  r->not_before_us = 0;
  r->update_time_us = now_us;
  r->stage = kStagePreparing;
  r->progress = JobProgress{};
}

// The first lease of any point starts its sweep.
void StartSweep(JobRecord* parent, int64_t now_us) {
  if (parent->state != JobState::kQueued || parent->child_count == 0) return;
  parent->state = JobState::kRunning;
  parent->stage = kStageRunning;
  if (parent->start_time_us == 0) parent->start_time_us = now_us;
  parent->update_time_us = now_us;
}

// Every end of an attempt drops the token (so it can never match again) but keeps
// worker_id as the record of who ran the last attempt.
void EndAttempt(JobRecord* r, JobState state, int64_t now_us) {
  r->state = state;
  r->end_time_us = now_us;
  r->update_time_us = now_us;
  r->lease_token.clear();
  r->lease_expire_us = 0;
}

void EndFailed(JobRecord* r, int error_code, const std::string& message, int64_t now_us) {
  EndAttempt(r, JobState::kFailed, now_us);
  r->error_code = error_code;
  r->error_message = message;
  // The worker's own error replaces a pending wall-time stop's.
  r->stop_reason = StopReason::kNone;
}

// A job asked to stop has stopped (acknowledged, or its lease lapsed): a wall-time stop
// ends FAILED with the error StopOverdue recorded; a client's cancel ends CANCELLED.
void EndStopped(JobRecord* r, int64_t now_us) {
  const bool wall_time = r->stop_reason == StopReason::kWallTime;
  EndAttempt(r, wall_time ? JobState::kFailed : JobState::kCancelled, now_us);
  if (!wall_time) {
    r->error_code = 0;
    r->error_message.clear();
  }
}

// A retry: back to QUEUED, not leased before not_before_us. The caller counts it.
void ReturnToQueue(JobRecord* r, int64_t not_before_us, int64_t now_us) {
  r->state = JobState::kQueued;
  r->not_before_us = not_before_us;
  r->update_time_us = now_us;
  r->worker_id.clear();
  r->lease_token.clear();
  r->lease_expire_us = 0;
}

void CancelQueued(JobRecord* r, int64_t now_us) {
  r->state = JobState::kCancelled;
  r->cancel_requested = true;
  r->end_time_us = now_us;
  r->update_time_us = now_us;
}

void AskToStop(JobRecord* r, int64_t now_us) {
  r->cancel_requested = true;
  r->update_time_us = now_us;
}

// Retry: FAILED or DEAD_LETTER -> QUEUED with a clean slate but the attempts.
void Requeue(JobRecord* r, int64_t now_us) {
  r->state = JobState::kQueued;
  r->lost_worker_attempts = 0;
  r->failed_run_attempts = 0;
  r->not_before_us = 0;
  r->error_code = 0;
  r->error_message.clear();
  r->cancel_requested = false;
  r->stop_reason = StopReason::kNone;
  r->end_time_us = 0;
  r->result_file.clear();
  r->worker_id.clear();
  r->lease_token.clear();
  r->lease_expire_us = 0;
  r->progress = JobProgress{};
  r->update_time_us = now_us;
}

// An ended sweep back to live: QUEUED (its next point's lease makes it RUNNING again).
void ReopenSweep(JobRecord* parent, int64_t now_us) {
  parent->state = JobState::kQueued;
  parent->error_code = 0;
  parent->error_message.clear();
  parent->result_file.clear();
  parent->end_time_us = 0;
  parent->stage = kStageQueued;
  parent->update_time_us = now_us;
}

bool IsFailedOrDeadLetter(JobState s) { return s == JobState::kFailed || s == JobState::kDeadLetter; }

}  // namespace

JobLifecycle::JobLifecycle(std::unique_ptr<JobRepository> repository) : repository_(std::move(repository)) {}

// --- creating -------------------------------------------------------------------------------

Status JobLifecycle::Create(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) {
  if (job.tenant.empty()) return Status::InvalidArgument("tenant is required");
  if (Status s = CheckNewJob(job, ""); !s.ok()) return s;
  JobRecord record;
  bool inserted = false;
  Status s = repository_->InTransaction([&] { return CreateInTransaction(job, now_us, &record, &inserted); });
  if (!s.ok()) return s;
  *out = std::move(record);
  if (created != nullptr) *created = inserted;
  return Status::Ok();
}

Status JobLifecycle::CreateInTransaction(const NewJob& job, int64_t now_us, JobRecord* out, bool* created) {
  *created = false;
  // 1. Idempotency first: a repeated request is answered even when the tenant is now at
  // its quota.
  bool repeated = false;
  if (Status s = FindRepeatedRequest(job, out, &repeated); !s.ok() || repeated) return s;
  // 2. The result cache: a hit queues nothing, so no quota can refuse it.
  CacheSource source;
  if (job.use_cache) {
    if (Status s = FindCacheSource(job.tenant, job.result_hash, &source); !s.ok()) return s;
  }
  // 3. The queued-jobs quota, counted in this transaction: no concurrent create can slip
  // in between the count and the insert.
  if (!source.found) {
    if (Status s = CheckQueuedQuota(job.tenant, job.max_queued_jobs, 1); !s.ok()) return s;
  }
  JobRecord row = NewRow(job, now_us, /*parent_id=*/"", /*point_index=*/-1, /*child_count=*/0);
  if (source.found) FinishAsCacheHit(&row, source.origin, source.result_file, now_us);
  if (Status s = InsertWithNewId(&row); !s.ok()) return s;
  if (Status s = Load(row.id, out); !s.ok()) return s;
  *created = true;
  return Status::Ok();
}

Status JobLifecycle::CreateWithChildren(const NewJob& parent, const std::vector<NewJob>& children, int64_t now_us,
                                        JobRecord* out, bool* created) {
  if (parent.tenant.empty()) return Status::InvalidArgument("tenant is required");
  if (children.empty()) return Status::InvalidArgument("a parent job needs at least one child");
  if (children.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
    return Status::InvalidArgument("too many children");
  }
  if (Status s = CheckNewJob(parent, ""); !s.ok()) return s;
  for (size_t i = 0; i < children.size(); ++i) {
    const std::string what = "child " + std::to_string(i) + ": ";
    if (!children[i].request_id.empty()) return Status::InvalidArgument(what + "request_id must be empty");
    if (!children[i].tenant.empty() && children[i].tenant != parent.tenant) {
      return Status::InvalidArgument(what + "tenant differs from the parent's");
    }
    if (Status s = CheckNewJob(children[i], what); !s.ok()) return s;
  }
  JobRecord record;
  bool inserted = false;
  // One transaction: a failure at any insert rolls back the parent and every child
  // inserted before it.
  Status s = repository_->InTransaction(
      [&] { return CreateWithChildrenInTransaction(parent, children, now_us, &record, &inserted); });
  if (!s.ok()) return s;
  *out = std::move(record);
  if (created != nullptr) *created = inserted;
  return Status::Ok();
}

Status JobLifecycle::CreateWithChildrenInTransaction(const NewJob& parent, const std::vector<NewJob>& children,
                                                     int64_t now_us, JobRecord* out, bool* created) {
  *created = false;
  bool repeated = false;
  if (Status s = FindRepeatedRequest(parent, out, &repeated); !s.ok() || repeated) return s;
  // Each point is looked up in the cache on its own: only the points that changed run.
  std::vector<CacheSource> sources(children.size());
  int64_t queued = 0;
  for (size_t i = 0; i < children.size(); ++i) {
    if (parent.use_cache) {
      if (Status s = FindCacheSource(parent.tenant, children[i].result_hash, &sources[i]); !s.ok()) return s;
    }
    if (!sources[i].found) ++queued;
  }
  if (queued > 0) {
    if (Status s = CheckQueuedQuota(parent.tenant, parent.max_queued_jobs, queued); !s.ok()) return s;
  }
  JobRecord parent_row = NewRow(parent, now_us, "", -1, static_cast<int>(children.size()));
  if (Status s = InsertWithNewId(&parent_row); !s.ok()) return s;
  for (size_t i = 0; i < children.size(); ++i) {
    NewJob child = children[i];
    child.tenant = parent.tenant;
    JobRecord row = NewRow(child, now_us, parent_row.id, static_cast<int>(i), 0);
    if (sources[i].found) FinishAsCacheHit(&row, sources[i].origin, sources[i].result_file, now_us);
    if (Status s = InsertWithNewId(&row); !s.ok()) return s;
  }
  if (Status s = Load(parent_row.id, out); !s.ok()) return s;
  *created = true;
  return Status::Ok();
}

// The job an earlier create with the same (tenant, request_id) made, if any.
Status JobLifecycle::FindRepeatedRequest(const NewJob& job, JobRecord* out, bool* found) {
  *found = false;
  if (job.request_id.empty()) return Status::Ok();
  StoredJob existing;
  if (Status s = repository_->FindByRequestId(job.tenant, job.request_id, &existing, found); !s.ok() || !*found) {
    return s;
  }
  *out = Visible(std::move(existing));
  return Status::Ok();
}

// The tenant's newest SUCCEEDED job with `hash`.
Status JobLifecycle::FindCacheSource(const std::string& tenant, const std::string& hash, CacheSource* out) {
  *out = CacheSource{};
  if (hash.empty()) return Status::Ok();
  StoredJob hit;
  bool found = false;
  if (Status s = repository_->FindNewestSucceeded(tenant, hash, &hit, &found); !s.ok() || !found) return s;
  out->found = true;
  out->result_file = hit.record.result_file;
  out->origin = hit.record.cached_from.empty() ? hit.record.id : hit.record.cached_from;
  return Status::Ok();
}

// ResourceExhausted when `adding` more queued jobs would take the tenant past `limit`
// (0 = none). The message is the one server/job_quotas.h gives for the other quotas.
Status JobLifecycle::CheckQueuedQuota(const std::string& tenant, int64_t limit, int64_t adding) {
  if (limit <= 0) return Status::Ok();
  int64_t queued = 0;
  if (Status s = repository_->CountQueuedNonParents(tenant, &queued); !s.ok()) return s;
  if (queued + adding <= limit) return Status::Ok();
  return Status::ResourceExhausted("quota max_queued_jobs of tenant " + tenant + ": limit " + std::to_string(limit) +
                                   ", in use " + std::to_string(queued) + ", this job needs " +
                                   std::to_string(adding) + " more");
}

Status JobLifecycle::InsertWithNewId(JobRecord* row) {
  for (int attempt = 1;; ++attempt) {
    std::string hex;
    if (Status s = RandomHex(8, &hex); !s.ok()) return s;
    row->id = "j" + hex;
    const Status s = repository_->Insert(*row, &row->seq);
    if (s.code() != Status::Code::kAlreadyExists || attempt == kIdAttempts) return s;
  }
}

// --- reading --------------------------------------------------------------------------------

Status JobLifecycle::Load(const std::string& id, JobRecord* out) {
  StoredJob stored;
  bool found = false;
  if (Status s = repository_->FindById(id, &stored, &found); !s.ok()) return s;
  if (!found) return NotFound(id);
  *out = Visible(std::move(stored));
  return Status::Ok();
}

// Another tenant's job is NotFound, never "permission denied".
Status JobLifecycle::LoadOfTenant(const std::string& tenant, const std::string& id, StoredJob* out) {
  bool found = false;
  if (Status s = repository_->FindById(id, out, &found); !s.ok()) return s;
  if (!found || out->record.tenant != tenant) return NotFound(id);
  return Status::Ok();
}

Status JobLifecycle::Get(const std::string& tenant, const std::string& id, JobRecord* out) {
  StoredJob stored;
  if (Status s = LoadOfTenant(tenant, id, &stored); !s.ok()) return s;
  *out = Visible(std::move(stored));
  return Status::Ok();
}

Status JobLifecycle::GetById(const std::string& id, JobRecord* out) { return Load(id, out); }

Status JobLifecycle::GetByRequestId(const std::string& tenant, const std::string& request_id, JobRecord* out,
                                    bool* found) {
  *found = false;
  if (request_id.empty()) return Status::InvalidArgument("request_id is required");
  StoredJob stored;
  if (Status s = repository_->FindByRequestId(tenant, request_id, &stored, found); !s.ok() || !*found) return s;
  *out = Visible(std::move(stored));
  return Status::Ok();
}

Status JobLifecycle::List(const ListFilter& filter, ListPage* out) {
  if (filter.tenant.empty()) return Status::InvalidArgument("tenant is required");
  if (filter.page_size < 0 || filter.page_size > kMaxPageSize) {
    return Status::InvalidArgument("page_size must be in 0..1000 (0 = default 50), got " +
                                   std::to_string(filter.page_size));
  }
  if (filter.after_seq < 0) return Status::InvalidArgument("invalid page token");
  const int page_size = filter.page_size == 0 ? kDefaultPageSize : filter.page_size;
  // One extra row tells whether another page exists without a COUNT query.
  std::vector<StoredJob> rows;
  if (Status s = repository_->ListPage(filter, page_size + 1, &rows); !s.ok()) return s;
  const bool more = static_cast<int>(rows.size()) > page_size;
  if (more) rows.resize(static_cast<size_t>(page_size));
  out->jobs.clear();
  for (StoredJob& row : rows) out->jobs.push_back(Visible(std::move(row)));
  out->next_after_seq = more ? out->jobs.back().seq : 0;
  return Status::Ok();
}

Status JobLifecycle::ListChildren(const std::string& parent_id, std::vector<JobRecord>* out) {
  out->clear();
  if (parent_id.empty()) return Status::InvalidArgument("parent id is required");
  std::vector<StoredJob> rows;
  if (Status s = repository_->ListChildren(parent_id, &rows); !s.ok()) return s;
  for (StoredJob& row : rows) out->push_back(Visible(std::move(row)));
  return Status::Ok();
}

Status JobLifecycle::CountOpenChildren(const std::string& parent_id, int64_t* open) {
  if (parent_id.empty()) return Status::InvalidArgument("parent id is required");
  return repository_->CountOpenChildren(parent_id, open);
}

Status JobLifecycle::ListFinishableParents(std::vector<std::string>* ids) {
  return repository_->ListFinishableParentIds(ids);
}

Status JobLifecycle::CountByState(std::map<JobState, int64_t>* out) { return repository_->CountByState(out); }

// --- retention ---------------------------------------------------------------------------

Status JobLifecycle::ListStoredResults(int64_t ended_before_us, int limit, std::vector<StoredResult>* out) {
  return repository_->ListStoredResults(ended_before_us, limit, out);
}

Status JobLifecycle::MarkResultRemoved(const std::string& result_file, int64_t now_us,
                                       std::vector<std::string>* job_ids) {
  if (result_file.empty()) return Status::InvalidArgument("result file is required");
  std::vector<std::string> marked;
  Status s = repository_->InTransaction([&]() -> Status {
    marked.clear();
    std::vector<StoredJob> rows;
    if (Status s = repository_->ListByResultFile(result_file, &rows); !s.ok()) return s;
    for (StoredJob& row : rows) {
      JobRecord& r = row.record;
      if (r.results_removed_us != 0) continue;
      r.results_removed_us = now_us;
      r.result_hash.clear();  // the cache must not hand out a file that is gone
      r.update_time_us = now_us;
      if (Status s = repository_->Update(r); !s.ok()) return s;
      marked.push_back(r.id);
    }
    return Status::Ok();
  });
  if (s.ok() && job_ids != nullptr) *job_ids = std::move(marked);
  return s;
}

// --- clients' changes -----------------------------------------------------------------------

Status JobLifecycle::RequestCancel(const std::string& tenant, const std::string& id, int64_t now_us,
                                   JobRecord* out) {
  JobRecord record;
  Status s = repository_->InTransaction([&]() -> Status {
    StoredJob stored;
    if (Status s = LoadOfTenant(tenant, id, &stored); !s.ok()) return s;
    JobRecord& row = stored.record;
    if (row.child_count > 0 && !IsTerminal(row.state)) {
      if (Status s = CancelSweep(stored, now_us); !s.ok()) return s;
    } else if (row.state == JobState::kQueued || row.state == JobState::kRunning) {
      // QUEUED ends at once; RUNNING goes through its worker, which stops and acknowledges.
      if (row.state == JobState::kQueued) {
        CancelQueued(&row, now_us);
      } else {
        AskToStop(&row, now_us);
      }
      if (Status s = repository_->Update(row); !s.ok()) return s;
    } else {
      record = Visible(std::move(stored));  // terminal: unchanged
      return Status::Ok();
    }
    return Load(id, &record);
  });
  if (!s.ok()) return s;
  *out = std::move(record);
  return Status::Ok();
}

// A sweep's points follow the single-job rules; the sweep itself only records the request
// (it ends in FinishParent once its running points have stopped).
Status JobLifecycle::CancelSweep(const StoredJob& parent, int64_t now_us) {
  std::vector<StoredJob> children;
  if (Status s = repository_->ListChildren(parent.record.id, &children); !s.ok()) return s;
  for (StoredJob& child : children) {
    JobRecord& c = child.record;
    if (c.state == JobState::kQueued) {
      CancelQueued(&c, now_us);
    } else if (c.state == JobState::kRunning) {
      AskToStop(&c, now_us);
    } else {
      continue;
    }
    if (Status s = repository_->Update(c); !s.ok()) return s;
  }
  JobRecord row = parent.record;
  AskToStop(&row, now_us);
  return repository_->Update(row);
}

Status JobLifecycle::Retry(const std::string& tenant, const std::string& id, int64_t now_us, JobRecord* out) {
  JobRecord record;
  Status s = repository_->InTransaction([&]() -> Status {
    StoredJob stored;
    if (Status s = LoadOfTenant(tenant, id, &stored); !s.ok()) return s;
    const JobRecord& row = stored.record;
    if (!IsFailedOrDeadLetter(row.state)) {
      return Status::FailedPrecondition(std::string("job ") + id + " is " + JobStateName(row.state) +
                                        "; only FAILED and DEAD_LETTER jobs can be retried");
    }
    Status s = row.child_count > 0 ? RetrySweep(row, now_us) : RetryPoint(row, now_us);
    if (!s.ok()) return s;
    return Load(id, &record);
  });
  if (!s.ok()) return s;
  *out = std::move(record);
  return Status::Ok();
}

// A sweep: its failed points run again; the sweep is live again (and finishable at once
// when no point failed, e.g. its table could not be written).
Status JobLifecycle::RetrySweep(const JobRecord& parent, int64_t now_us) {
  std::vector<StoredJob> children;
  if (Status s = repository_->ListChildren(parent.id, &children); !s.ok()) return s;
  for (StoredJob& child : children) {
    if (!IsFailedOrDeadLetter(child.record.state)) continue;
    Requeue(&child.record, now_us);
    if (Status s = repository_->Update(child.record); !s.ok()) return s;
  }
  JobRecord row = parent;
  ReopenSweep(&row, now_us);
  return repository_->Update(row);
}

// A single job, or a point of a sweep, which reopens its ended sweep unless it was cancelled.
Status JobLifecycle::RetryPoint(const JobRecord& point, int64_t now_us) {
  if (!point.parent_id.empty()) {
    StoredJob parent;
    bool found = false;
    if (Status s = repository_->FindById(point.parent_id, &parent, &found); !s.ok()) return s;
    if (found && IsTerminal(parent.record.state)) {
      if (parent.record.state == JobState::kCancelled || parent.record.cancel_requested) {
        return Status::FailedPrecondition("job " + point.id + " is a point of sweep " + parent.record.id +
                                          ", which was cancelled; retry the sweep's points only while it is not");
      }
      ReopenSweep(&parent.record, now_us);
      if (Status s = repository_->Update(parent.record); !s.ok()) return s;
    }
  }
  JobRecord row = point;
  Requeue(&row, now_us);
  return repository_->Update(row);
}

// --- workers' changes -----------------------------------------------------------------------

Status JobLifecycle::LeaseNext(const std::string& worker_id, int64_t lease_duration_us, int64_t now_us,
                               std::optional<JobRecord>* out, const LeaseLimits& limits) {
  if (worker_id.empty()) return Status::InvalidArgument("worker_id is required");
  if (lease_duration_us <= 0) return Status::InvalidArgument("lease duration must be > 0");
  out->reset();
  std::optional<JobRecord> leased;
  Status s = repository_->InTransaction([&]() -> Status {
    // Tenants at their running limit are skipped, so their queued jobs wait (counted in
    // this transaction: two workers leasing at once cannot both take the last slot).
    std::vector<std::string> blocked;
    if (!limits.max_running_per_tenant.empty()) {
      std::map<std::string, int64_t> running;
      if (Status s = repository_->CountRunningNonParentsByTenant(&running); !s.ok()) return s;
      for (const auto& [tenant, count] : running) {
        const auto it = limits.max_running_per_tenant.find(tenant);
        if (it != limits.max_running_per_tenant.end() && it->second > 0 && count >= it->second) {
          blocked.push_back(tenant);
        }
      }
    }
    StoredJob next;
    bool found = false;
    if (Status s = repository_->FindNextLeasable(now_us, blocked, &next, &found); !s.ok() || !found) return s;
    std::string token;
    if (Status s = RandomHex(16, &token); !s.ok()) return s;
    JobRecord& row = next.record;
    StartAttempt(&row, worker_id, token, now_us + lease_duration_us, now_us);
    if (Status s = repository_->Update(row); !s.ok()) return s;
    if (!row.parent_id.empty()) {
      StoredJob parent;
      if (Status s = repository_->FindById(row.parent_id, &parent, &found); !s.ok()) return s;
      if (found && parent.record.state == JobState::kQueued) {
        StartSweep(&parent.record, now_us);
        if (Status s = repository_->Update(parent.record); !s.ok()) return s;
      }
    }
    JobRecord record;
    if (Status s = Load(row.id, &record); !s.ok()) return s;
    leased = std::move(record);
    return Status::Ok();
  });
  if (!s.ok()) return s;
  *out = std::move(leased);
  return Status::Ok();
}

Status JobLifecycle::LoadLeaseHolder(const std::string& id, const std::string& lease_token, JobRecord* out) {
  StoredJob stored;
  bool found = false;
  if (Status s = repository_->FindById(id, &stored, &found); !s.ok()) return s;
  if (!found) return NotFound(id);
  const JobRecord& row = stored.record;
  if (row.state == JobState::kRunning && row.lease_token == lease_token) {
    *out = std::move(stored.record);
    return Status::Ok();
  }
  const std::string why = row.state == JobState::kRunning ? "the token does not match the current lease"
                                                          : std::string("the job is ") + JobStateName(row.state);
  return Status::FailedPrecondition("lease on job " + id + " is no longer held (" + why + ")");
}

// Only the current token matches, so a worker whose lease lapsed cannot touch a re-leased
// job: a stale token is FailedPrecondition before anything is written.
Status JobLifecycle::FencedTransition(const std::string& id, const std::string& lease_token,
                                      const std::function<void(JobRecord*)>& transition) {
  if (lease_token.empty()) return NoToken(id);
  return repository_->InTransaction([&]() -> Status {
    JobRecord row;
    if (Status s = LoadLeaseHolder(id, lease_token, &row); !s.ok()) return s;
    transition(&row);
    return repository_->Update(row);
  });
}

Status JobLifecycle::Heartbeat(const std::string& id, const std::string& lease_token, int stage,
                               const JobProgress& progress, int64_t lease_duration_us, int64_t now_us,
                               bool* cancel_requested) {
  // NaN would be stored as NULL and trip the NOT NULL constraint with an opaque message.
  if (!std::isfinite(progress.fraction)) return Status::InvalidArgument("progress fraction must be finite");
  if (lease_duration_us <= 0) return Status::InvalidArgument("lease duration must be > 0");
  bool requested = false;
  Status s = FencedTransition(id, lease_token, [&](JobRecord* r) {
    r->stage = stage;
    r->progress = progress;
    if (!std::isfinite(r->progress.eta_seconds)) r->progress.eta_seconds = -1.0;
    // After a wall-time stop or a client's cancel the lease runs out instead of being
    // extended: a worker that keeps heartbeating but never stops (stuck in I/O, say) still
    // ends within one lease, its grace, and ReclaimExpiredLeases then ends the job.
    if (r->stop_reason != StopReason::kWallTime && !r->cancel_requested) {
      r->lease_expire_us = now_us + lease_duration_us;
    }
    r->update_time_us = now_us;
    requested = r->cancel_requested;
  });
  if (!s.ok()) return s;
  if (cancel_requested != nullptr) *cancel_requested = requested;
  return Status::Ok();
}

Status JobLifecycle::Complete(const std::string& id, const std::string& lease_token, const std::string& result_file,
                              int64_t now_us) {
  return FencedTransition(id, lease_token, [&](JobRecord* r) {
    EndAttempt(r, JobState::kSucceeded, now_us);
    r->result_file = result_file;
    r->results_removed_us = 0;
    r->progress.fraction = 1;
    r->error_code = 0;
    r->error_message.clear();
    r->stop_reason = StopReason::kNone;
  });
}

Status JobLifecycle::Fail(const std::string& id, const std::string& lease_token, int error_code,
                          const std::string& message, int64_t now_us) {
  return FencedTransition(id, lease_token, [&](JobRecord* r) { EndFailed(r, error_code, message, now_us); });
}

Status JobLifecycle::FailTransient(const std::string& id, const std::string& lease_token, int error_code,
                                   const std::string& message, const RetryPolicy& policy, int64_t now_us,
                                   JobState* state) {
  if (lease_token.empty()) return NoToken(id);
  if (policy.max_failed_run_attempts < 1) return Status::InvalidArgument("max_failed_run_attempts must be >= 1");
  JobState to = JobState::kRunning;
  Status s = FencedTransition(id, lease_token, [&](JobRecord* r) {
    const int n = r->failed_run_attempts + 1;
    if (r->cancel_requested) {
      // Someone wants it stopped: running it again would defy them.
      EndFailed(r, error_code, message, now_us);
    } else if (n >= policy.max_failed_run_attempts) {
      EndAttempt(r, JobState::kDeadLetter, now_us);
      r->failed_run_attempts = n;
      r->error_code = error_code;
      r->error_message = "the run failed " + std::to_string(n) +
                         " times with a transient error (max_failed_run_attempts = " +
                         std::to_string(policy.max_failed_run_attempts) + "); last error: " + message;
    } else {
      // The error stays on the queued retry: it shows why it is one.
      ReturnToQueue(r, now_us + RetryBackoffMicros(policy, n), now_us);
      r->failed_run_attempts = n;
      r->error_code = error_code;
      r->error_message = message;
    }
    to = r->state;
  });
  if (!s.ok()) return s;
  if (state != nullptr) *state = to;
  return Status::Ok();
}

Status JobLifecycle::AcknowledgeCancel(const std::string& id, const std::string& lease_token, int64_t now_us) {
  return FencedTransition(id, lease_token, [&](JobRecord* r) { EndStopped(r, now_us); });
}

// --- the server's reaper --------------------------------------------------------------------

Status JobLifecycle::ReclaimExpiredLeases(const RetryPolicy& policy, int64_t now_us,
                                          std::vector<JobTransition>* out) {
  if (out != nullptr) out->clear();
  if (policy.max_lost_worker_attempts < 1) return Status::InvalidArgument("max_lost_worker_attempts must be >= 1");
  std::vector<JobTransition> transitions;
  Status s = repository_->InTransaction([&]() -> Status {
    transitions.clear();
    std::vector<StoredJob> lapsed;
    if (Status s = repository_->ListLapsedLeases(now_us, &lapsed); !s.ok()) return s;
    for (StoredJob& stored : lapsed) {
      JobRecord& r = stored.record;
      const int n = r.lost_worker_attempts + 1;
      if (r.cancel_requested) {
        // Asked to stop and gone: the stop is done.
        EndStopped(&r, now_us);
      } else if (n >= policy.max_lost_worker_attempts) {
        std::string why = "the worker was lost " + std::to_string(n) +
                          " times (its lease expired; max_lost_worker_attempts = " +
                          std::to_string(policy.max_lost_worker_attempts) + ")";
        if (!r.error_message.empty()) why += "; last error: " + r.error_message;
        EndAttempt(&r, JobState::kDeadLetter, now_us);
        r.lost_worker_attempts = n;
        r.error_code = kLostCode;
        r.error_message = std::move(why);
      } else {
        ReturnToQueue(&r, now_us + RetryBackoffMicros(policy, n), now_us);
        r.lost_worker_attempts = n;
      }
      if (Status s = repository_->Update(r); !s.ok()) return s;
      JobTransition& t = transitions.emplace_back();
      t.id = r.id;
      t.state = r.state;
      t.kind = r.kind;
      t.parent_id = r.parent_id;
      t.start_time_us = r.start_time_us;
      t.end_time_us = IsTerminal(r.state) ? now_us : 0;
      t.not_before_us = r.state == JobState::kQueued ? r.not_before_us : 0;
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (out != nullptr) *out = std::move(transitions);
  return Status::Ok();
}

Status JobLifecycle::StopOverdue(int64_t default_max_wall_us, int64_t now_us, std::vector<std::string>* ids) {
  if (ids != nullptr) ids->clear();
  if (default_max_wall_us < 0) return Status::InvalidArgument("the default wall-time limit must be >= 0");
  std::vector<std::string> stopped;
  Status s = repository_->InTransaction([&]() -> Status {
    stopped.clear();
    std::vector<StoredJob> overdue;
    if (Status s = repository_->ListPastWallLimit(default_max_wall_us, now_us, &overdue); !s.ok()) return s;
    for (StoredJob& stored : overdue) {
      JobRecord& r = stored.record;
      if (r.cancel_requested) continue;  // already asked to stop: left alone
      const bool own = r.max_wall_us > 0;
      const int64_t limit = own ? r.max_wall_us : default_max_wall_us;
      // Recorded now: the error the job will end with when it stops.
      AskToStop(&r, now_us);
      r.stop_reason = StopReason::kWallTime;
      r.error_code = kLostCode;
      r.error_message = "the run exceeded its wall-time limit of " + SecondsText(limit) + " s (" +
                        (own ? "spec.max_wall_seconds" : "sorterd --max-job-wall-seconds") +
                        "); it was stopped and is not retried";
      if (Status s = repository_->Update(r); !s.ok()) return s;
      stopped.push_back(r.id);
    }
    return Status::Ok();
  });
  if (!s.ok()) return s;
  if (ids != nullptr) *ids = std::move(stopped);
  return Status::Ok();
}

// --- sweeps ---------------------------------------------------------------------------------

Status JobLifecycle::FinishParent(const std::string& id, JobState state, int error_code, const std::string& message,
                                  const std::string& result_file, int64_t now_us, bool* finished) {
  if (!IsTerminal(state)) return Status::InvalidArgument("a parent finishes in a terminal state");
  *finished = false;
  bool done = false;
  Status s = repository_->InTransaction([&]() -> Status {
    StoredJob stored;
    bool found = false;
    if (Status s = repository_->FindById(id, &stored, &found); !s.ok()) return s;
    JobRecord& r = stored.record;
    // Repeating it is harmless: an ended parent, or one with a point still open, stays.
    if (!found || r.child_count == 0 || IsTerminal(r.state)) return Status::Ok();
    int64_t open = 0;
    if (Status s = repository_->CountOpenChildren(id, &open); !s.ok() || open > 0) return s;
    r.state = state;
    r.error_code = error_code;
    r.error_message = message;
    r.result_file = result_file;
    r.results_removed_us = 0;  // a retried sweep's new table
    r.stage = kStageDone;
    r.end_time_us = now_us;
    r.update_time_us = now_us;
    if (Status s = repository_->Update(r); !s.ok()) return s;
    done = true;
    return Status::Ok();
  });
  if (!s.ok()) return s;
  *finished = done;
  return Status::Ok();
}

}  // namespace sorter::storage
