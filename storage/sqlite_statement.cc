#include "storage/sqlite_statement.h"

namespace sorter::storage {

Status SqliteError(sqlite3* db, int rc, std::string_view what) {
  std::string msg = "sqlite: ";
  msg += what;
  msg += ": ";
  // sqlite3_errmsg describes the most recent failure on the connection, which for a
  // failed open/prepare/step is the one at hand; errstr is the fallback without a handle.
  msg += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  const int primary = rc & 0xff;
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) return Status::Corruption(msg);
  return Status::IoError(msg);
}

SqliteStatement::~SqliteStatement() {
  if (st_ != nullptr) {
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
  }
}

void SqliteStatement::Bind(int i, std::string_view v) {
  sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

void SqliteStatement::BindBlob(int i, std::string_view v) {
  // A non-null pointer with size 0 binds an empty blob, not NULL (spec is NOT NULL).
  static const char kEmpty = 0;
  sqlite3_bind_blob(st_, i, v.empty() ? &kEmpty : v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

std::string SqliteStatement::Text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, col));
  if (p == nullptr) return {};
  return std::string(p, static_cast<size_t>(sqlite3_column_bytes(st_, col)));
}

std::string SqliteStatement::Blob(int col) const {
  // column_blob returns NULL for a zero-length blob.
  const auto* p = static_cast<const char*>(sqlite3_column_blob(st_, col));
  if (p == nullptr) return {};
  return std::string(p, static_cast<size_t>(sqlite3_column_bytes(st_, col)));
}

Status ExecSqliteScript(sqlite3* db, std::string_view script, std::string_view what) {
  const char* p = script.data();
  const char* end = script.data() + script.size();
  while (p < end) {
    sqlite3_stmt* st = nullptr;
    const char* tail = nullptr;
    int rc = sqlite3_prepare_v2(db, p, static_cast<int>(end - p), &st, &tail);
    if (rc != SQLITE_OK) return SqliteError(db, rc, std::string(what) + ": prepare script");
    p = tail;
    if (st == nullptr) continue;  // whitespace or a comment
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    }
    Status s = rc == SQLITE_DONE ? Status::Ok() : SqliteError(db, rc, std::string(what) + ": run script");
    sqlite3_finalize(st);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

Status QuerySqliteText(sqlite3* db, const char* sql, std::string_view what, std::string* out) {
  sqlite3_stmt* st = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
  if (rc != SQLITE_OK) return SqliteError(db, rc, std::string(what) + ": " + sql);
  out->clear();
  rc = sqlite3_step(st);
  if (rc == SQLITE_ROW) {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    if (p != nullptr) out->assign(p, static_cast<size_t>(sqlite3_column_bytes(st, 0)));
  }
  Status s = (rc == SQLITE_ROW || rc == SQLITE_DONE) ? Status::Ok() : SqliteError(db, rc, std::string(what) + ": " + sql);
  sqlite3_finalize(st);
  return s;
}

}  // namespace sorter::storage
