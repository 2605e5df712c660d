// The SQLite plumbing of the campaign store (campaign_store.cpp): error messages with the OS
// reason, a prepared statement, transactions. Internal to campaign/io: campaign_store.hpp is the
// interface.
#pragma once

#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <string>

namespace dicamp::campaign::store_detail {

std::int64_t mtime_ns(const struct stat& st);
std::string now_iso();

// SQLite's message, with the OS reason of a failed file operation ("disk I/O error, File too
// large"; "database or disk is full, No space left on device"). sqlite3_system_errno() reads
// errno only after SQLite's clean-up calls, so `os_errno` (errno right after the failing call,
// cleared before it) is the fallback.
std::string sqlite_reason(sqlite3* db, int os_errno);

// RunError "<path>: <what> (SQLite: <reason>)".
[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& what,
                       int os_errno = 0);

class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      fail(db, path, std::string("prepare ") + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  bool step() {
    errno = 0;
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, path_, "step", errno);
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(s_, c); }

 private:
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* s_ = nullptr;
};

// `what` names the operation in the error message (default: the SQL itself).
void exec(sqlite3* db, const std::string& path, const char* sql, const char* what = nullptr);

// BEGIN IMMEDIATE ... COMMIT, rolled back if the body or the COMMIT fails (after a failed
// COMMIT, e.g. SQLITE_FULL, the transaction may still be open: every later BEGIN would fail).
template <class F>
void transaction(sqlite3* db, const std::string& path, F&& body) {
  exec(db, path, "BEGIN IMMEDIATE");
  try {
    body();
    exec(db, path, "COMMIT");
  } catch (...) {
    if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

// A URI for sqlite3_open_v2 with SQLITE_OPEN_URI: the path percent-encoded where URI syntax
// would read it differently.
std::string file_uri(const std::string& path, const char* query);

}  // namespace dicamp::campaign::store_detail
