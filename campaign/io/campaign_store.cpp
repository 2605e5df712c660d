#include "campaign/io/campaign_store.hpp"

#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/sqlite_support.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {

struct CampaignStore::Db {
  sqlite3* db = nullptr;
  std::string path, dir;
  ~Db() {
    if (db) sqlite3_close(db);
  }
};

using namespace store_detail;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS campaign (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, path TEXT NOT NULL, config TEXT NOT NULL, config_hash TEXT NOT NULL,
  seed INTEGER NOT NULL, dicamp_version TEXT NOT NULL, updated TEXT NOT NULL,
  shard TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS cases (
  id TEXT PRIMARY KEY, weight REAL NOT NULL, phases TEXT NOT NULL, levels TEXT NOT NULL,
  duration_s REAL NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0, error TEXT NOT NULL DEFAULT '',
  termination TEXT NOT NULL DEFAULT '', wall_s REAL NOT NULL DEFAULT 0,
  result_file TEXT NOT NULL DEFAULT '', checksum TEXT NOT NULL DEFAULT '',
  in_plan INTEGER NOT NULL DEFAULT 1, updated TEXT NOT NULL,
  result_bytes INTEGER NOT NULL DEFAULT -1, result_mtime_ns INTEGER NOT NULL DEFAULT -1);
CREATE TABLE IF NOT EXISTS runs (
  id INTEGER PRIMARY KEY AUTOINCREMENT, host TEXT NOT NULL, pid INTEGER NOT NULL,
  ranks INTEGER NOT NULL, jobs INTEGER NOT NULL, started TEXT NOT NULL, ended TEXT,
  outcome TEXT);
)sql";

}  // namespace

bool CampaignStore::exists(const std::string& dir) {
  return fs::exists(fs::path(dir) / "campaign.sqlite");
}

void CampaignStore::open_read_only(const std::string& dir) {
  const std::string wal = db_->path + "-wal";
  std::error_code ec;
  const bool has_wal = fs::exists(wal, ec) && fs::file_size(wal, ec) > 0;
  const std::string uri = file_uri(db_->path, has_wal ? "?mode=ro" : "?immutable=1");
  if (sqlite3_open_v2(uri.c_str(), &db_->db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) !=
      SQLITE_OK)
    fail(db_->db, db_->path, "cannot open read-only");
  sqlite3_busy_timeout(db_->db, 10000);
  try {
    Stmt q(db_->db, db_->path, "SELECT count(*) FROM cases");
    q.step();
  } catch (const RunError& e) {
    if (!has_wal) throw;
    throw RunError(db_->path + ": the store has a write-ahead log (" + wal +
                   ") with commits not yet in the database, and reading it needs write access to " +
                   dir + " (" + e.what() +
                   "): run `dicamp status` once where the folder is writable, or copy it");
  }
  db_->dir = dir;
}

CampaignStore::CampaignStore(const std::string& dir, StoreAccess access)
    : db_(std::make_unique<Db>()) {
  db_->path = (fs::path(dir) / "campaign.sqlite").string();
  if (access == StoreAccess::read_only) {
    open_read_only(dir);
    return;
  }
  if (sqlite3_open_v2(db_->path.c_str(), &db_->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK)
    fail(db_->db, db_->path, "cannot open");
  sqlite3_busy_timeout(db_->db, 10000);
  try {
    exec(db_->db, db_->path, "PRAGMA journal_mode = WAL");
  } catch (const RunError&) {
    // SQLite opens a file it may not write read-only and then fails on the WAL files with
    // "unable to open database file": say what is wrong instead.
    if (sqlite3_db_readonly(db_->db, "main") != 1) throw;
    std::string why = "the database file is read-only";
    if (::access(dir.c_str(), W_OK) != 0)
      why = std::strerror(errno);
    else if (::access(db_->path.c_str(), W_OK) != 0)
      why = std::strerror(errno);
    throw RunError(db_->path + ": cannot open the store for writing: " + why);
  }
  // NORMAL in WAL mode: a commit survives the process being killed (only a power loss can lose
  // the last commits, and then the result files are re-verified by checksum on resume).
  exec(db_->db, db_->path, "PRAGMA synchronous = NORMAL");
  exec(db_->db, db_->path, kSchema, "cannot create the tables");
  // Stores written before result_bytes or result_mtime_ns existed: add them (-1: unknown).
  bool has_bytes = false, has_mtime = false;
  {
    Stmt q(db_->db, db_->path, "SELECT name FROM pragma_table_info('cases')");
    while (q.step()) {
      has_bytes = has_bytes || q.text(0) == "result_bytes";
      has_mtime = has_mtime || q.text(0) == "result_mtime_ns";
    }
  }
  if (!has_bytes)
    exec(db_->db, db_->path,
         "ALTER TABLE cases ADD COLUMN result_bytes INTEGER NOT NULL DEFAULT -1",
         "cannot add the result_bytes column");
  if (!has_mtime)
    exec(db_->db, db_->path,
         "ALTER TABLE cases ADD COLUMN result_mtime_ns INTEGER NOT NULL DEFAULT -1",
         "cannot add the result_mtime_ns column");
  bool has_shard = false;
  {
    Stmt q(db_->db, db_->path, "SELECT name FROM pragma_table_info('campaign')");
    while (q.step()) has_shard = has_shard || q.text(0) == "shard";
  }
  if (!has_shard)
    exec(db_->db, db_->path, "ALTER TABLE campaign ADD COLUMN shard TEXT NOT NULL DEFAULT ''",
         "cannot add the shard column");
  db_->dir = dir;
}

CampaignStore::~CampaignStore() = default;

SyncReport CampaignStore::sync(const CampaignPlan& plan) {
  std::lock_guard lock(mutex_);
  SyncReport r;
  sqlite3* db = db_->db;
  const std::string& path = db_->path;
  transaction(db, path, [&] {
    {
      Stmt q(db, path, "SELECT config_hash, shard FROM campaign WHERE id = 1");
      if (q.step()) {
        r.config_changed = q.text(0) != plan.config_hash;
        // One folder, one shard: another shard's cases would be retired from this store.
        if (q.text(1) != plan.shard) {
          auto name = [](const std::string& s) {
            return s.empty() ? std::string("the whole campaign") : "shard " + s;
          };
          throw InputError(
              db_->dir + ": this folder holds " + name(q.text(1)) + ", not " + name(plan.shard) +
              ": give each shard its own folder (post reads them together: dicamp post A B ...)");
        }
      }
    }
    Stmt up(
        db, path,
        "INSERT INTO campaign (id, name, path, config, config_hash, seed, dicamp_version, updated, "
        "shard) "
        "VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) ON CONFLICT(id) DO UPDATE SET name = ?1, path "
        "= ?2, "
        "config = ?3, config_hash = ?4, seed = ?5, dicamp_version = ?6, updated = ?7, shard = ?8");
    up.bind(1, plan.name)
        .bind(2, plan.path)
        .bind(3, plan.config_text)
        .bind(4, plan.config_hash)
        .bind(5, static_cast<std::int64_t>(plan.seed))
        .bind(6, std::string(DICAMP_VERSION))
        .bind(7, now_iso())
        .bind(8, plan.shard);
    up.step();
    exec(db, path,
         "CREATE TEMP TABLE IF NOT EXISTS plan_ids (id TEXT PRIMARY KEY); DELETE FROM plan_ids");
    Stmt ins_id(db, path, "INSERT INTO plan_ids (id) VALUES (?1)");
    Stmt ins(
        db, path,
        "INSERT INTO cases (id, weight, phases, levels, duration_s, status, updated) "
        "VALUES (?1, ?2, ?3, ?4, ?5, 'pending', ?6) ON CONFLICT(id) DO UPDATE SET weight = ?2, "
        "phases = ?3, levels = ?4, in_plan = 1");
    const std::string now = now_iso();
    std::int64_t before = 0;
    {
      Stmt c(db, path, "SELECT count(*) FROM cases");
      c.step();
      before = c.integer(0);
    }
    for (const auto& c : plan.cases) {
      std::string levels;
      for (std::size_t a = 0; a < c.levels.size(); ++a)
        levels += (a ? "," : "") + plan.axes[a].name + "=" + c.levels[a];
      ins.bind(1, c.id)
          .bind(2, c.weight)
          .bind(3, c.phases)
          .bind(4, levels)
          .bind(5, c.duration_s)
          .bind(6, now);
      ins.step();
      ins.reset();
      ins_id.bind(1, c.id);
      ins_id.step();
      ins_id.reset();
    }
    Stmt c(db, path, "SELECT count(*) FROM cases");
    c.step();
    r.added = c.integer(0) - before;
    r.kept = static_cast<std::int64_t>(plan.cases.size()) - r.added;
    exec(db, path, "UPDATE cases SET in_plan = 0 WHERE id NOT IN (SELECT id FROM plan_ids)");
    Stmt ret(db, path, "SELECT count(*) FROM cases WHERE in_plan = 0");
    ret.step();
    r.retired = ret.integer(0);
  });
  return r;
}

RecoverReport CampaignStore::recover(const std::string& dir, bool retry_failed, ResumeCheck check) {
  std::lock_guard lock(mutex_);
  sqlite3* db = db_->db;
  const std::string& path = db_->path;
  RecoverReport report;
  transaction(db, path, [&] {
    // Attempts that never reached an outcome do not count (see interrupted cases in the run).
    exec(db, path,
         "UPDATE cases SET status = 'pending', attempts = max(attempts - 1, 0) WHERE status = "
         "'running'");
    report.reset_running = sqlite3_changes(db);
    if (retry_failed) {
      exec(db, path, "UPDATE cases SET status = 'pending', attempts = 0 WHERE status = 'failed'");
      report.retried_failed = sqlite3_changes(db);
    }
    // A case counts as done only if its file is there as recorded: size and modification time
    // (a stat), or with ResumeCheck::checksum its whole checksum (one read of every file).
    {
      Stmt q(db, path,
             "SELECT id, result_file, checksum, result_bytes, result_mtime_ns FROM cases "
             "WHERE status IN ('done', 'failed') AND result_file != '' ORDER BY id");
      while (q.step()) {
        const std::string rel = q.text(1), recorded = q.text(2);
        const std::int64_t bytes = q.integer(3), mtime = q.integer(4);
        const fs::path f = fs::path(dir) / rel;
        struct stat st {};
        std::string why;
        if (::stat(f.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
          why = "result file " + rel + " is missing";
        } else if (bytes >= 0 && st.st_size < bytes) {
          why = "result file " + rel + " is truncated (" + std::to_string(st.st_size) + " of " +
                std::to_string(bytes) + " bytes)";
        } else if (bytes >= 0 && st.st_size > bytes) {
          why = "result file " + rel + " has changed (" + std::to_string(st.st_size) + " bytes, " +
                std::to_string(bytes) + " recorded)";
        } else if (check == ResumeCheck::checksum || bytes < 0 || mtime < 0 ||
                   mtime_ns(st) != mtime) {
          // Without a recorded size and time, or touched since (same size, new time): read it.
          std::string now;
          try {
            now = file_checksum(f.string());
          } catch (const std::exception& e) {
            why = "result file " + rel + " cannot be read: " + e.what();
          }
          if (why.empty() && now != recorded)
            why = "result file " + rel + " fails its checksum (corrupted: " + now + ", " +
                  recorded + " recorded)";
          else if (why.empty() && mtime_ns(st) != mtime)
            report.touched.emplace_back(q.text(0), mtime_ns(st));  // intact: record its new time
          report.checksummed++;
        }
        if (!why.empty()) report.requeued.emplace_back(q.text(0), why);
      }
    }
    Stmt up(db, path, "UPDATE cases SET status = 'pending', error = ?2 WHERE id = ?1");
    for (const auto& [id, why] : report.requeued) {
      up.bind(1, id).bind(2, "re-queued: " + why);
      up.step();
      up.reset();
    }
    Stmt touch(db, path, "UPDATE cases SET result_mtime_ns = ?2 WHERE id = ?1");
    for (const auto& [id, mtime] : report.touched) {
      touch.bind(1, id).bind(2, mtime);
      touch.step();
      touch.reset();
    }
  });
  return report;
}

void CampaignStore::mark_finished(const std::string& id, bool ok, const std::string& termination,
                                  const std::string& error, double wall_s,
                                  const std::string& result_file, const std::string& checksum) {
  finish_many({FinishedCase{id, ok, termination, error, wall_s, result_file, checksum}});
}

// One transaction for the lot: rank 0 records what its ranks finished since the last tick.
void CampaignStore::finish_many(const std::vector<FinishedCase>& done) {
  if (done.empty()) return;
  std::lock_guard lock(mutex_);
  transaction(db_->db, db_->path, [&] {
    Stmt s(db_->db, db_->path,
           "UPDATE cases SET status = ?2, termination = ?3, error = ?4, wall_s = ?5, result_file = "
           "?6, "
           "checksum = ?7, updated = ?8, result_bytes = ?9, result_mtime_ns = ?10 WHERE id = ?1");
    const std::string now = now_iso();
    for (const FinishedCase& c : done) {
      std::int64_t bytes = -1, mtime = -1;
      struct stat st {};
      if (!c.result_file.empty() &&
          ::stat((fs::path(db_->dir) / c.result_file).c_str(), &st) == 0) {
        bytes = static_cast<std::int64_t>(st.st_size);
        mtime = mtime_ns(st);
      }
      s.bind(1, c.id)
          .bind(2, std::string(c.ok ? "done" : "failed"))
          .bind(3, c.termination)
          .bind(4, c.error)
          .bind(5, c.wall_s)
          .bind(6, c.result_file)
          .bind(7, c.checksum)
          .bind(8, now)
          .bind(9, bytes)
          .bind(10, mtime);
      s.step();
      s.reset();
    }
  });
}

void CampaignStore::mark_running_many(const std::vector<std::string>& ids) {
  if (ids.empty()) return;
  std::lock_guard lock(mutex_);
  transaction(db_->db, db_->path, [&] {
    Stmt s(
        db_->db, db_->path,
        "UPDATE cases SET status = 'running', attempts = attempts + 1, updated = ?2 WHERE id = ?1");
    const std::string now = now_iso();
    for (const std::string& id : ids) {
      s.bind(1, id).bind(2, now);
      s.step();
      s.reset();
    }
  });
}

void CampaignStore::mark_pending_many(const std::vector<std::string>& ids) {
  if (ids.empty()) return;
  std::lock_guard lock(mutex_);
  transaction(db_->db, db_->path, [&] {
    Stmt s(db_->db, db_->path,
           "UPDATE cases SET status = 'pending', attempts = max(attempts - 1, 0) WHERE id = ?1");
    for (const std::string& id : ids) {
      s.bind(1, id);
      s.step();
      s.reset();
    }
  });
}

std::int64_t CampaignStore::begin_run(int ranks, int jobs) {
  std::lock_guard lock(mutex_);
  std::int64_t id = 0;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  transaction(db_->db, db_->path, [&] {
    Stmt s(db_->db, db_->path,
           "INSERT INTO runs (host, pid, ranks, jobs, started) VALUES (?1, ?2, ?3, ?4, ?5)");
    s.bind(1, std::string(host))
        .bind(2, static_cast<std::int64_t>(getpid()))
        .bind(3, static_cast<std::int64_t>(ranks))
        .bind(4, static_cast<std::int64_t>(jobs))
        .bind(5, now_iso());
    s.step();
    id = sqlite3_last_insert_rowid(db_->db);
  });
  return id;
}

void CampaignStore::end_run(std::int64_t run, const std::string& outcome) {
  std::lock_guard lock(mutex_);
  transaction(db_->db, db_->path, [&] {
    Stmt s(db_->db, db_->path, "UPDATE runs SET ended = ?2, outcome = ?3 WHERE id = ?1");
    s.bind(1, run).bind(2, now_iso()).bind(3, outcome);
    s.step();
  });
}

StoreCounts CampaignStore::counts() const {
  std::lock_guard lock(mutex_);
  StoreCounts c;
  Stmt q(db_->db, db_->path,
         "SELECT status, in_plan, count(*) FROM cases GROUP BY status, in_plan");
  while (q.step()) {
    const std::int64_t n = q.integer(2);
    if (q.integer(1) == 0) {
      c.retired += n;
      continue;
    }
    c.total += n;
    const std::string s = q.text(0);
    (s == "pending"   ? c.pending
     : s == "running" ? c.running
     : s == "done"    ? c.done
                      : c.failed) += n;
  }
  return c;
}

std::vector<CaseRow> CampaignStore::cases(const std::string& status) const {
  std::lock_guard lock(mutex_);
  std::vector<CaseRow> rows;
  Stmt q(db_->db, db_->path,
         "SELECT id, status, error, termination, result_file, checksum, phases, levels, weight, "
         "wall_s, "
         "attempts, in_plan, updated, result_bytes FROM cases WHERE ?1 = '' OR status = ?1 ORDER "
         "BY id");
  q.bind(1, status);
  while (q.step()) {
    CaseRow r;
    r.id = q.text(0);
    r.status = q.text(1);
    r.error = q.text(2);
    r.termination = q.text(3);
    r.result_file = q.text(4);
    r.checksum = q.text(5);
    r.phases = q.text(6);
    r.levels = q.text(7);
    r.weight = q.real(8);
    r.wall_s = q.real(9);
    r.attempts = static_cast<int>(q.integer(10));
    r.in_plan = q.integer(11) != 0;
    r.updated = q.text(12);
    r.result_bytes = q.integer(13);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<std::string> CampaignStore::pending_in_plan() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> ids;
  Stmt q(db_->db, db_->path,
         "SELECT id FROM cases WHERE status = 'pending' AND in_plan = 1 ORDER BY id");
  while (q.step()) ids.push_back(q.text(0));
  return ids;
}

std::string CampaignStore::campaign_name() const {
  std::lock_guard lock(mutex_);
  Stmt q(db_->db, db_->path, "SELECT name FROM campaign WHERE id = 1");
  return q.step() ? q.text(0) : std::string();
}

std::string CampaignStore::shard() const {
  std::lock_guard lock(mutex_);
  Stmt q(db_->db, db_->path, "SELECT shard FROM campaign WHERE id = 1");
  return q.step() ? q.text(0) : std::string();
}

std::uint64_t CampaignStore::campaign_seed() const {
  std::lock_guard lock(mutex_);
  Stmt q(db_->db, db_->path, "SELECT seed FROM campaign WHERE id = 1");
  return q.step() ? static_cast<std::uint64_t>(q.integer(0)) : 0;
}

std::string CampaignStore::campaign_path() const {
  std::lock_guard lock(mutex_);
  Stmt q(db_->db, db_->path, "SELECT path FROM campaign WHERE id = 1");
  return q.step() ? q.text(0) : std::string();
}

}  // namespace dicamp::campaign
