// The campaign store: one SQLite database `<out>/campaign.sqlite` (WAL journal,
// synchronous = NORMAL, every write transaction BEGIN IMMEDIATE) with three tables:
//
//   campaign (one row)  name, path, config (the campaign file's text), config_hash, seed
//   cases               id (hash of the resolved parameters), weight, phases, levels, duration_s,
//                       status pending|running|done|failed, attempts, error, termination,
//                       wall_s, result_file (relative to <out>), checksum, in_plan
//   runs                host, pid, ranks, jobs, started, ended, outcome
//
// Durability: a case's result file is renamed into place (AtomicFile) before its row says done,
// so a done row always has its file; a killed run may leave a finished file whose row is still
// running, which recover() turns back into pending (the case is re-run and the file replaced by
// an identical one). Under MPI only rank 0 opens the store. Methods are thread-safe (one
// connection behind a mutex).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace dicamp::campaign {

struct CampaignPlan;

struct CaseRow {
  std::string id, status, error, termination, result_file, checksum, phases, levels;
  double weight = 0.0, wall_s = 0.0;
  int attempts = 0;
  bool in_plan = true;
};

struct StoreCounts {
  std::int64_t total = 0, pending = 0, running = 0, done = 0, failed = 0, retired = 0;
};

struct SyncReport {
  std::int64_t added = 0;      // ids new to the store (new or changed cases)
  std::int64_t kept = 0;       // ids already in the store
  std::int64_t retired = 0;    // ids in the store that the campaign no longer has
  bool config_changed = false;
};

class CampaignStore {
 public:
  // Opens (creating if needed) <dir>/campaign.sqlite. Throws RunError.
  explicit CampaignStore(const std::string& dir);
  ~CampaignStore();
  CampaignStore(const CampaignStore&) = delete;
  CampaignStore& operator=(const CampaignStore&) = delete;

  static bool exists(const std::string& dir);

  // Records the campaign and inserts the plan's cases (new ids pending), marking ids that the
  // plan no longer contains as not in the plan.
  SyncReport sync(const CampaignPlan& plan);
  // After a crash or kill: running rows -> pending; done rows whose file is missing or whose
  // checksum differs -> pending; with retry_failed, failed -> pending. Returns rows reset.
  std::int64_t recover(const std::string& dir, bool retry_failed);

  void mark_running(const std::string& id);
  void mark_pending(const std::string& id);
  void mark_finished(const std::string& id, bool ok, const std::string& termination,
                     const std::string& error, double wall_s, const std::string& result_file,
                     const std::string& checksum);

  std::int64_t begin_run(int ranks, int jobs);
  void end_run(std::int64_t run, const std::string& outcome);

  StoreCounts counts() const;
  std::vector<CaseRow> cases() const;  // in id order
  std::vector<std::string> pending_in_plan() const;  // ids to run, id order
  std::string campaign_name() const;

 private:
  struct Db;
  std::unique_ptr<Db> db_;
  mutable std::mutex mutex_;
};

}  // namespace dicamp::campaign
