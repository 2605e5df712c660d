// The campaign store: one SQLite database `<out>/campaign.sqlite` (WAL journal,
// synchronous = NORMAL, every write transaction BEGIN IMMEDIATE) with three tables:
//
//   campaign (one row)  name, path, config (the campaign file's text), config_hash, seed,
//                       dicamp_version, updated, shard ("I/N" for `dicamp run --shard`, else "")
//   cases               id (hash of the resolved parameters), weight, phases, levels, duration_s,
//                       status pending|running|done|failed, attempts (runs that reached an
//                       outcome), error (the failure, or why a case was re-queued), termination,
//                       wall_s, result_file (relative to <out>), checksum, result_bytes,
//                       result_mtime_ns (size and modification time when recorded), in_plan,
//                       updated
//   runs                host, pid, ranks, jobs, started, ended, outcome
//
// Durability: a case's result file is renamed into place (AtomicFile) before its row says done,
// so a done row always has its file; a killed run may leave a finished file whose row is still
// running: the next run adopts it (campaign_run.cpp) instead of computing it again. Under MPI
// only rank 0 opens the store. Methods are thread-safe (one connection behind a mutex). Every
// failure throws RunError naming the database and SQLite's reason with the OS one
// ("campaign.sqlite: COMMIT (SQLite: database or disk is full, No space left on device)").
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace dicamp::campaign {

struct CampaignPlan;

struct CaseRow {
  std::string id, status, error, termination, result_file, checksum, phases, levels;
  std::string
      updated;  // ISO 8601 UTC, seconds: when the row last changed (mark_running: the start)
  double weight = 0.0, wall_s = 0.0;
  int attempts = 0;
  std::int64_t result_bytes = -1;  // size of the result file when recorded (-1 unknown)
  bool in_plan = true;
};

struct RecoverReport {
  std::int64_t reset_running = 0;   // running rows reset to pending (attempt not counted)
  std::int64_t retried_failed = 0;  // failed rows reset by --retry-failed
  // done/failed rows whose result file is missing, truncated or corrupted: (id, why)
  std::vector<std::pair<std::string, std::string>> requeued;
  std::int64_t checksummed = 0;  // files read whole (ResumeCheck::checksum, or touched ones)
  // Intact files with a new modification time: (id, that time), recorded now.
  std::vector<std::pair<std::string, std::int64_t>> touched;
};

// How a resume checks the recorded results: `stat` compares size and modification time with
// the recorded ones (a file whose time changed is read whole); `checksum` reads every file.
// Post always checks every file it reads by checksum (post.cpp), so a same-size, same-time
// damage is still named before it reaches a table.
enum class ResumeCheck { stat, checksum };

// A case's end as recorded by finish_many.
struct FinishedCase {
  std::string id;
  bool ok = false;
  std::string termination, error;
  double wall_s = 0.0;
  std::string result_file, checksum;
};

struct StoreCounts {
  std::int64_t total = 0, pending = 0, running = 0, done = 0, failed = 0, retired = 0;
};

struct SyncReport {
  std::int64_t added = 0;    // ids new to the store (new or changed cases)
  std::int64_t kept = 0;     // ids already in the store
  std::int64_t retired = 0;  // ids in the store that the campaign no longer has
  bool config_changed = false;
};

// read_only: for status, post and report on folders they may not write (an archive, a
// colleague's share): nothing is created or changed in the folder. A store without a WAL file
// is opened immutable; one with a WAL (a run was killed, or is running) is opened read-only so
// that its last commits are seen, and where that needs a write (no -shm file, read-only folder)
// the error says so instead of showing a stale store.
enum class StoreAccess { read_write, read_only };

class CampaignStore {
 public:
  // Opens (read_write: creating if needed) <dir>/campaign.sqlite. Throws RunError.
  explicit CampaignStore(const std::string& dir, StoreAccess access = StoreAccess::read_write);
  ~CampaignStore();
  CampaignStore(const CampaignStore&) = delete;
  CampaignStore& operator=(const CampaignStore&) = delete;

  static bool exists(const std::string& dir);

  // Records the campaign and inserts the plan's cases (new ids pending), marking ids that the
  // plan no longer contains as not in the plan.
  SyncReport sync(const CampaignPlan& plan);
  // After a crash or kill: running rows -> pending (their attempt not counted; the run adopts
  // the finished ones first); done or failed rows whose file is missing, truncated or changed
  // (ResumeCheck) -> pending, with the reason in `error`; with retry_failed, failed -> pending.
  RecoverReport recover(const std::string& dir, bool retry_failed,
                        ResumeCheck check = ResumeCheck::stat);

  void mark_finished(const std::string& id, bool ok, const std::string& termination,
                     const std::string& error, double wall_s, const std::string& result_file,
                     const std::string& checksum);
  // One transaction for all of them (rank 0's grouped commits; mark_finished is one of these).
  void mark_running_many(const std::vector<std::string>& ids);  // attempts + 1
  void mark_pending_many(const std::vector<std::string>& ids);  // abandoned: attempts - 1
  void finish_many(const std::vector<FinishedCase>& done);

  std::int64_t begin_run(int ranks, int jobs);
  void end_run(std::int64_t run, const std::string& outcome);

  StoreCounts counts() const;
  // In id order; only those with this status unless it is empty.
  std::vector<CaseRow> cases(const std::string& status = "") const;
  std::vector<std::string> pending_in_plan() const;  // ids to run, id order
  std::string campaign_name() const;
  std::string campaign_path() const;  // the campaign file of the last sync ("" if none)
  std::string shard() const;          // "I/N" for a `dicamp run --shard` folder, else ""
  std::uint64_t campaign_seed() const;

 private:
  void open_read_only(const std::string& dir);
  struct Db;
  std::unique_ptr<Db> db_;
  mutable std::mutex mutex_;
};

}  // namespace dicamp::campaign
