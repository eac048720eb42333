// The JobRepository of a SQLite file: the schema of storage/sqlite_job_schema.h, WAL,
// synchronous=FULL (unless options.unsafe_no_fsync), one connection under one mutex, and
// group commit of concurrent transactions (see sqlite_job_repository.cc).
#pragma once

#include <memory>
#include <string>

#include "storage/job_repository.h"
#include "storage/job_store.h"
#include "storage/status.h"

namespace sorter::storage {

// Opens (creating if needed) the file at `path` and migrates its schema to the current
// version. ":memory:" gives a private in-memory database.
Status OpenSqliteJobRepository(const std::string& path, const SqliteStoreOptions& options,
                               std::unique_ptr<JobRepository>* out);

}  // namespace sorter::storage
