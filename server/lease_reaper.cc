#include "server/lease_reaper.h"

#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "server/clock.h"

namespace sorter::server {

LeaseReaper::LeaseReaper(storage::JobStore* store, JobEvents* events, std::chrono::milliseconds period,
                         std::function<void(const std::string& job_id)> on_job_finished)
    : store_(store), events_(events), period_(period), on_job_finished_(std::move(on_job_finished)) {}

LeaseReaper::~LeaseReaper() { Stop(); }

void LeaseReaper::Start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(mu_);
    stop_ = false;
  }
  thread_ = std::thread([this] { Loop(); });
}

void LeaseReaper::Stop() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LeaseReaper::RunOnce() {
  std::vector<std::string> expired;
  if (Status s = store_->ExpireLeases(NowMicros(), &expired); !s.ok()) {
    // Transient (e.g. the database is busy): the next pass retries.
    std::cerr << "lease reaper: " << s.ToString() << std::endl;
    return;
  }
  for (const std::string& id : expired) {
    std::cerr << "lease reaper: lease on job " << id << " expired" << std::endl;
    events_->Notify(id);
    // A re-queued job is not finished; the hook looks the job up and ignores it.
    if (on_job_finished_) on_job_finished_(id);
  }
}

void LeaseReaper::Loop() {
  std::unique_lock lock(mu_);
  while (!stop_) {
    lock.unlock();
    RunOnce();
    lock.lock();
    wake_.wait_for(lock, period_, [this] { return stop_; });
  }
}

}  // namespace sorter::server
