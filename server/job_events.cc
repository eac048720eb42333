#include "server/job_events.h"

#include <functional>

namespace sorter::server {

size_t JobEvents::BucketOf(const std::string& job_id) { return std::hash<std::string>{}(job_id) % kBuckets; }

void JobEvents::Notify(const std::string& job_id) {
  Bucket& b = buckets_[BucketOf(job_id)];
  {
    std::lock_guard lock(mu_);
    ++b.version;
  }
  b.changed.notify_all();
}

uint64_t JobEvents::Version(const std::string& job_id) const {
  std::lock_guard lock(mu_);
  return buckets_[BucketOf(job_id)].version;
}

bool JobEvents::WaitForChange(const std::string& job_id, uint64_t seen, std::chrono::milliseconds timeout) {
  Bucket& b = buckets_[BucketOf(job_id)];
  std::unique_lock lock(mu_);
  return b.changed.wait_for(lock, timeout, [&] { return b.version != seen; });
}

}  // namespace sorter::server
