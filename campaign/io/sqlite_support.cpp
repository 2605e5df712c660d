#include "campaign/io/sqlite_support.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "core/error.hpp"

namespace dicamp::campaign::store_detail {

std::int64_t mtime_ns(const struct stat& st) {
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

std::string now_iso() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string sqlite_reason(sqlite3* db, int os_errno) {
  if (!db) return "out of memory";
  std::string m = sqlite3_errmsg(db);
  switch (sqlite3_errcode(db) & 0xff) {
    case SQLITE_IOERR:
    case SQLITE_FULL:
    case SQLITE_CANTOPEN:
    case SQLITE_READONLY: {
      const int err = sqlite3_system_errno(db) ? sqlite3_system_errno(db) : os_errno;
      if (err) m += std::string(", ") + std::strerror(err);
      break;
    }
    default:
      break;
  }
  return m;
}

[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& what,
                       int os_errno) {
  throw RunError(path + ": " + what + " (SQLite: " + sqlite_reason(db, os_errno) + ")");
}

void exec(sqlite3* db, const std::string& path, const char* sql, const char* what) {
  errno = 0;
  if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK)
    fail(db, path, what ? what : sql, errno);
}

std::string file_uri(const std::string& path, const char* query) {
  std::string out = "file:";
  for (const unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + query;
}

}  // namespace dicamp::campaign::store_detail
