// Small pieces of the SQLite C API shared by the job store's schema and its repository:
// errors as Status, a prepared statement in use, and constant scripts.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "storage/status.h"

namespace sorter::storage {

// Corruption for a damaged file (the server refuses to start on it rather than carry on),
// IoError for everything else.
Status SqliteError(sqlite3* db, int rc, std::string_view what);

// A statement in use, reset on scope exit: a statement left mid-step keeps a read
// transaction open, which in WAL mode pins the WAL and blocks checkpoints.
class SqliteStatement {
 public:
  explicit SqliteStatement(sqlite3_stmt* st) : st_(st) {}
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  void Bind(int i, std::string_view v);
  void BindBlob(int i, std::string_view v);
  void Bind(int i, int64_t v) { sqlite3_bind_int64(st_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int(st_, i, v); }
  void Bind(int i, double v) { sqlite3_bind_double(st_, i, v); }
  void BindNull(int i) { sqlite3_bind_null(st_, i); }
  // Binds by parameter name (":state"); a name the statement does not use is skipped, so
  // one binder serves statements that use different subsets of the columns.
  template <typename T>
  void BindNamed(const char* name, const T& v) {
    if (const int i = sqlite3_bind_parameter_index(st_, name); i > 0) Bind(i, v);
  }
  void BindNamedBlob(const char* name, std::string_view v) {
    if (const int i = sqlite3_bind_parameter_index(st_, name); i > 0) BindBlob(i, v);
  }

  // SQLITE_ROW, SQLITE_DONE or an error code.
  int Step() { return sqlite3_step(st_); }
  std::string Text(int col) const;
  std::string Blob(int col) const;
  int64_t Int64(int col) const { return sqlite3_column_int64(st_, col); }
  int Int(int col) const { return sqlite3_column_int(st_, col); }
  double Double(int col) const { return sqlite3_column_double(st_, col); }

 private:
  sqlite3_stmt* st_;
};

// Runs constant SQL (pragmas, migrations); may hold several statements.
Status ExecSqliteScript(sqlite3* db, std::string_view script, std::string_view what);
// The first column of the first row of `sql` as text ("" when there is no row).
Status QuerySqliteText(sqlite3* db, const char* sql, std::string_view what, std::string* out);

}  // namespace sorter::storage
