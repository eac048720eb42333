// The job store's schema: the migrations that bring a file to the current version.
#pragma once

#include <sqlite3.h>

#include <string>

#include "storage/status.h"

namespace sorter::storage {

// In one BEGIN IMMEDIATE transaction: creates schema_migrations if missing, applies every
// migration above the recorded version and records each. A file of a newer version than
// this binary knows is FailedPrecondition, so an old binary never writes to a newer schema.
// `path` names the file in messages.
Status MigrateJobSchema(sqlite3* db, const std::string& path);

}  // namespace sorter::storage
