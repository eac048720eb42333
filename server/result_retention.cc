#include "server/result_retention.h"

#include <filesystem>
#include <set>
#include <utility>

#include "rpc/structured_log.h"
#include "server/checkpoint_service.h"
#include "server/clock.h"

namespace sorter::server {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "<stem>.h5" and the snapshot sidecars of the same stem (worker/snapshot_output.h).
std::vector<std::string> FilesOf(const std::string& result_file) {
  const std::string stem = EndsWith(result_file, ".h5") ? result_file.substr(0, result_file.size() - 3) : result_file;
  return {result_file, stem + ".particles.h5", stem + ".particles.xdmf"};
}

}  // namespace

ResultRetention::ResultRetention(storage::JobStore* store, StoredBytes* stored, JobEvents* events,
                                 CheckpointServiceImpl* checkpoints, ResultRetentionOptions options)
    : store_(store), stored_(stored), events_(events), checkpoints_(checkpoints), options_(std::move(options)) {}

ResultRetention::~ResultRetention() { Stop(); }

void ResultRetention::Start() {
  if (options_.result_ttl_us <= 0 && options_.checkpoint_ttl_us <= 0) return;
  task_.Start(options_.period, [this] { RunOnce(NowMicros()); });
}

Status ResultRetention::RemoveFile(const std::string& result_file, int64_t now_us, std::vector<std::string>* job_ids) {
  std::vector<std::string> marked;
  if (Status s = store_->MarkResultRemoved(result_file, now_us, &marked); !s.ok()) return s;
  std::error_code ec;
  for (const std::string& name : FilesOf(result_file)) {
    std::filesystem::remove(options_.results_dir + "/" + name, ec);
  }
  if (stored_ != nullptr) stored_->Remove(result_file);
  if (events_ != nullptr) {
    for (const std::string& id : marked) events_->Notify(id);
  }
  if (job_ids != nullptr) *job_ids = std::move(marked);
  return Status::Ok();
}

int ResultRetention::RunOnce(int64_t now_us) {
  int removed = 0;
  if (options_.result_ttl_us > 0) {
    const int64_t cutoff = now_us - options_.result_ttl_us;
    for (;;) {
      std::vector<storage::StoredResult> expired;
      if (Status s = store_->ListStoredResults(cutoff, options_.batch, &expired); !s.ok()) {
        rpc::Log(rpc::LogLevel::kWarn, "retention_error", {{"step", "list"}, {"error", s.ToString()}});
        break;
      }
      int batch_removed = 0;
      for (const storage::StoredResult& r : expired) {
        std::vector<std::string> jobs;
        if (Status s = RemoveFile(r.result_file, now_us, &jobs); !s.ok()) {
          rpc::Log(rpc::LogLevel::kWarn, "retention_error",
                   {{"step", "remove"}, {"file", r.result_file}, {"error", s.ToString()}});
          continue;
        }
        ++batch_removed;
        rpc::Log(rpc::LogLevel::kInfo, "result_expired",
                 {{"file", r.result_file}, {"tenant", r.tenant}, {"jobs", std::to_string(jobs.size())}});
      }
      removed += batch_removed;
      // A short batch was the last; a batch that removed nothing would only repeat.
      if (static_cast<int>(expired.size()) < options_.batch || batch_removed == 0) break;
    }
  }
  if (options_.checkpoint_ttl_us > 0 && checkpoints_ != nullptr) {
    checkpoints_->RemoveNotRunningOlderThan(now_us - options_.checkpoint_ttl_us);
  }
  return removed;
}

int ResultRetention::RemoveUnreferenced() {
  std::vector<storage::StoredResult> stored;
  if (Status s = store_->ListStoredResults(INT64_MAX, 0, &stored); !s.ok()) {
    // Without the list nothing can be told apart: remove nothing.
    rpc::Log(rpc::LogLevel::kWarn, "retention_error", {{"step", "unreferenced"}, {"error", s.ToString()}});
    return 0;
  }
  std::set<std::string> keep;
  for (const storage::StoredResult& r : stored) {
    for (const std::string& name : FilesOf(r.result_file)) keep.insert(name);
  }
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(options_.results_dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = !name.empty() && name[0] == 'j' &&
                      (EndsWith(name, ".h5") || EndsWith(name, ".particles.xdmf"));
    if (!ours || keep.count(name) != 0 || !entry.is_regular_file()) continue;
    std::error_code rm;
    if (std::filesystem::remove(entry.path(), rm)) {
      ++removed;
      rpc::Log(rpc::LogLevel::kInfo, "unreferenced_result_removed", {{"file", name}});
    }
  }
  return removed;
}

}  // namespace sorter::server
