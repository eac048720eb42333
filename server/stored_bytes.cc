#include "server/stored_bytes.h"

#include <filesystem>
#include <vector>

#include "server/asset_store.h"

namespace sorter::server {

Status StoredBytes::Load(storage::JobStore* store) {
  std::vector<storage::StoredResult> stored;
  if (Status s = store->ListStoredResults(INT64_MAX, 0, &stored); !s.ok()) return s;
  std::lock_guard lock(mu_);
  for (const storage::StoredResult& r : stored) AddLocked(r.result_file, r.tenant);
  return Status::Ok();
}

void StoredBytes::AddJob(const storage::JobRecord& job) {
  if (job.result_file.empty() || job.results_removed_us != 0) return;
  std::lock_guard lock(mu_);
  AddLocked(job.result_file, job.tenant);
}

void StoredBytes::AddLocked(const std::string& file, const std::string& tenant) {
  if (files_.count(file) != 0) return;
  std::error_code ec;
  const auto size = std::filesystem::file_size(results_dir_ + "/" + file, ec);
  const int64_t bytes = ec ? 0 : static_cast<int64_t>(size);
  files_[file] = Entry{tenant, bytes};
  tenant_bytes_[tenant] += bytes;
}

void StoredBytes::Remove(const std::string& result_file) {
  std::lock_guard lock(mu_);
  auto it = files_.find(result_file);
  if (it == files_.end()) return;
  tenant_bytes_[it->second.tenant] -= it->second.bytes;
  files_.erase(it);
}

int64_t StoredBytes::ResultBytes(const std::string& tenant) const {
  std::lock_guard lock(mu_);
  auto it = tenant_bytes_.find(tenant);
  return it == tenant_bytes_.end() ? 0 : it->second;
}

int64_t StoredBytes::AssetBytes(const std::string& tenant) const {
  return assets_ == nullptr ? 0 : assets_->TenantBytes(tenant);
}

}  // namespace sorter::server
