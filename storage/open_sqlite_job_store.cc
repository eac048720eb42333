// The server's job store: the lifecycle's policy over the SQLite repository.
#include <memory>

#include "storage/job_lifecycle.h"
#include "storage/job_store.h"
#include "storage/sqlite_job_repository.h"

namespace sorter::storage {

Status OpenSqliteJobStore(const std::string& path, std::unique_ptr<JobStore>* out) {
  return OpenSqliteJobStore(path, SqliteStoreOptions{}, out);
}

Status OpenSqliteJobStore(const std::string& path, const SqliteStoreOptions& options,
                          std::unique_ptr<JobStore>* out) {
  std::unique_ptr<JobRepository> repository;
  if (Status s = OpenSqliteJobRepository(path, options, &repository); !s.ok()) return s;
  *out = std::make_unique<JobLifecycle>(std::move(repository));
  return Status::Ok();
}

}  // namespace sorter::storage
