#include "server/lease_reaper.h"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "rpc/structured_log.h"
#include "server/clock.h"
#include "server/metrics.h"

namespace sorter::server {
namespace {

LeaseReaperOptions MakeOptions(std::chrono::milliseconds period,
                               std::function<void(const std::string& job_id)> on_job_finished) {
  LeaseReaperOptions options;
  options.period = period;
  options.on_job_finished = std::move(on_job_finished);
  return options;
}

std::string SecondsText(int64_t us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", static_cast<double>(us) * 1e-6);
  return buf;
}

}  // namespace

LeaseReaper::LeaseReaper(storage::JobStore* store, JobEvents* events, LeaseReaperOptions options)
    : store_(store), events_(events), options_(std::move(options)) {}

LeaseReaper::LeaseReaper(storage::JobStore* store, JobEvents* events, std::chrono::milliseconds period,
                         std::function<void(const std::string& job_id)> on_job_finished)
    : LeaseReaper(store, events, MakeOptions(period, std::move(on_job_finished))) {}

LeaseReaper::~LeaseReaper() { Stop(); }

void LeaseReaper::RunOnce() {
  // Wall-time limits first: a job past its limit whose lease also lapsed then ends FAILED
  // (DEADLINE_EXCEEDED) in the same pass instead of being retried.
  std::vector<std::string> stopped;
  if (Status s = store_->StopOverdue(options_.default_max_wall_us, NowMicros(), &stopped); !s.ok()) {
    // Transient (e.g. the database is busy): the next pass retries.
    rpc::Log(rpc::LogLevel::kWarn, "reaper_error", {{"step", "wall_time"}, {"error", s.ToString()}});
  }
  for (const std::string& id : stopped) {
    rpc::Log(rpc::LogLevel::kWarn, "job_wall_time_exceeded", {{"job", id}, {"action", "stop requested"}});
    events_->Notify(id);
  }

  std::vector<storage::JobTransition> expired;
  const int64_t now = NowMicros();
  if (Status s = store_->ReclaimExpiredLeases(options_.retry, now, &expired); !s.ok()) {
    rpc::Log(rpc::LogLevel::kWarn, "reaper_error", {{"step", "leases"}, {"error", s.ToString()}});
    return;
  }
  if (!expired.empty()) ServerMetrics::Global().CountLeaseExpiries(static_cast<int>(expired.size()));
  for (const storage::JobTransition& t : expired) {
    switch (t.state) {
      case storage::JobState::kQueued:
        ServerMetrics::Global().CountRetry("lost_worker");
        rpc::Log(rpc::LogLevel::kWarn, "job_retry",
                 {{"job", t.id}, {"reason", "lost_worker"}, {"backoff_s", SecondsText(t.not_before_us - now)}});
        break;
      case storage::JobState::kDeadLetter:
        ServerMetrics::Global().CountDeadLetter();
        rpc::Log(rpc::LogLevel::kError, "job_dead_letter", {{"job", t.id}, {"reason", "lost_worker"}});
        break;
      default:
        rpc::Log(rpc::LogLevel::kWarn, "lease_expired",
                 {{"job", t.id}, {"state", storage::JobStateName(t.state)}});
        break;
    }
    if (storage::IsTerminal(t.state) && t.start_time_us > 0) {
      ServerMetrics::Global().ObserveJobDuration(t.kind, storage::JobStateName(t.state),
                                                 static_cast<double>(t.end_time_us - t.start_time_us) * 1e-6);
    }
    events_->Notify(t.id);
    // A re-queued job is not finished; the hook looks the job up and ignores it.
    if (options_.on_job_finished) options_.on_job_finished(t.id);
  }
}

}  // namespace sorter::server
