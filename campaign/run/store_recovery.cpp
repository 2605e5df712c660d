#include "campaign/run/store_recovery.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/case_threads.hpp"
#include "campaign/run/result_writer.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign::run_detail {
namespace {

using namespace result_schema;

// Removes temporaries a killed run left behind (result files not yet renamed, and the scratch
// folder that runs before this one kept in the output folder).
void remove_stale(const std::string& out) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(fs::path(out) / kCasesFolder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(".tmp-") != std::string::npos)
      fs::remove(it->path(), ec);
  fs::remove_all(fs::path(out) / ".scratch", ec);
}

std::int64_t iso_seconds(const std::string& iso) {
  std::tm tm{};
  if (!strptime(iso.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm)) return -1;
  return static_cast<std::int64_t>(timegm(&tm));
}

// The outcome a result file records (termination, error, wall time); throws when unreadable.
void read_outcome(const H5Reader& h5, CaseOutcome& o) {
  o.termination = h5.read_strings(kTermination.path).at(0);
  o.ok = o.termination == core::termination_name(core::Termination::completed);
  if (!o.ok) o.error = h5.read_strings(kReason.path).at(0);
  o.wall_s = h5.attr_double(kWallS.object, kWallS.name);
}

bool is_regular_file(const std::string& f, struct stat& st) {
  return ::stat(f.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// The outcome recorded in a finished result file, if `f` is one written after `since` (ISO).
std::optional<CaseOutcome> outcome_of_result(const std::string& out, const std::string& id,
                                             const std::string& since) {
  const std::string f = result_path(out, id);
  struct stat st {};
  if (!is_regular_file(f, st)) return std::nullopt;
  const std::int64_t t0 = iso_seconds(since);
  if (t0 < 0 || static_cast<std::int64_t>(st.st_mtim.tv_sec) < t0)
    return std::nullopt;  // older than the attempt
  try {
    const H5Reader h5(f, H5Open::sealed);
    CaseOutcome o;
    read_outcome(h5, o);
    o.result_file = result_rel(id);
    o.checksum = file_checksum(f);
    return o;
  } catch (const std::exception&) {
    return std::nullopt;  // not a complete result after all: the case runs again
  }
}

// Rows still running belong to an attempt that was killed (or whose end the store could not
// record). A result file that attempt renamed into place is complete (AtomicFile): its outcome
// is recorded now instead of computing the case again. Returns the number adopted; the
// others go back to pending in CampaignStore::recover.
std::int64_t adopt_interrupted(CampaignStore& store, const std::string& out) {
  std::int64_t adopted = 0;
  for (const CaseRow& r : store.cases("running")) {
    const auto o = outcome_of_result(out, r.id, r.updated);
    if (!o) continue;
    store.mark_finished(r.id, o->ok, o->termination, o->error, o->wall_s, o->result_file,
                        o->checksum);
    ++adopted;
  }
  return adopted;
}

// Why the result file of `c` cannot stand for a run of it now, or "" when it can: it must be
// a complete result (HDF5 readable throughout, its content digest verified) of this very case
// (case id, resolved inputs and model revision as planned).
std::string result_file_problem(const H5Reader& h5, const CampaignPlan& plan,
                                const PlannedCase& c) {
  if (!h5.has_attr(kCaseId.object, kCaseId.name) ||
      h5.attr_string(kCaseId.object, kCaseId.name) != c.id)
    return "written for another case id";
  if (!h5.has_attr(kModelRevision.object, kModelRevision.name) ||
      h5.attr_int(kModelRevision.object, kModelRevision.name) != core::kModelRevision)
    return "written by another model revision";
  if (h5.read_strings(kCaseToml.path) != std::vector<std::string>{c.case_text})
    return "its inputs differ from the plan's";
  auto same_file = [&](const char* p, int idx) {
    if (idx < 0) return !h5.exists(p);
    return h5.exists(p) &&
           h5.read_strings(p) ==
               std::vector<std::string>{plan.resolved_files[static_cast<std::size_t>(idx)]};
  };
  if (!same_file(kAircraftToml.path, c.aircraft_text) || !same_file(kShipToml.path, c.ship_text))
    return "its aircraft or ship inputs differ from the plan's";
  if (!h5.has_attr(kContentDigest.object, kContentDigest.name))
    return "it carries no content digest (written before dicamp recorded one)";
  if (h5.attr_string(kContentDigest.object, kContentDigest.name) != digest_text(content_digest(h5)))
    return "its content fails its digest (damaged)";
  return {};
}

// Why the result file `f` of `c` is not adopted ("" when it is), its outcome in `o` if it is.
std::string check_result_file(const std::string& f, const CampaignPlan& plan, const PlannedCase& c,
                              CaseOutcome& o) {
  std::string why = h5_seal_problem(f);  // before libhdf5 parses a byte of it
  if (!why.empty()) return why;
  try {
    const H5Reader h5(f);
    why = result_file_problem(h5, plan, c);
    if (why.empty()) read_outcome(h5, o);
  } catch (const std::exception& e) {
    why = std::string("unreadable (") + e.what() + ")";
  }
  return why;
}

// A store that lost its rows (campaign.sqlite or its WAL deleted, an older copy restored) has
// pending cases whose result files are still in cases/: each that verifies
// (result_file_problem) is recorded with its outcome instead of being computed again; the
// others are left pending (the run removes and recomputes them). Only rows that never recorded
// a result are considered (a row re-queued by recover, or reset by --retry-failed, keeps its
// result_file and is run again). Returns (adopted, rejected).
std::pair<std::int64_t, std::int64_t> adopt_result_files(CampaignStore& store,
                                                         const CampaignPlan& plan,
                                                         const std::string& out) {
  std::int64_t adopted = 0, rejected = 0;
  for (const CaseRow& r : store.cases("pending")) {
    if (!r.in_plan || !r.result_file.empty()) continue;
    const PlannedCase* c = find_case(plan, r.id);
    const std::string f = result_path(out, r.id);
    struct stat st {};
    if (!c || !is_regular_file(f, st)) continue;
    CaseOutcome o;
    if (const std::string why = check_result_file(f, plan, *c, o); !why.empty()) {
      ++rejected;
      std::printf("result file %s not adopted: %s; the case runs again\n", result_rel(r.id).c_str(),
                  why.c_str());
      continue;
    }
    o.result_file = result_rel(r.id);
    o.checksum = file_checksum(f);
    store.mark_finished(r.id, o.ok, o.termination, o.error, o.wall_s, o.result_file, o.checksum);
    ++adopted;
  }
  return {adopted, rejected};
}

std::string plural(std::int64_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// " (a; b; c)" of what recovery did, or "" when nothing.
std::string recovery_note(std::int64_t adopted, const RecoverReport& rec, std::int64_t from_files,
                          std::int64_t not_adopted) {
  std::vector<std::string> notes;
  if (adopted)
    notes.push_back(plural(adopted, "finished result") + " of an interrupted run adopted");
  if (rec.reset_running)
    notes.push_back(std::to_string(rec.reset_running) + " reset from an interrupted run");
  if (!rec.requeued.empty())
    notes.push_back(std::to_string(rec.requeued.size()) +
                    " re-queued (result file missing or damaged)");
  if (from_files)
    notes.push_back(plural(from_files, "result file") +
                    " not in the store adopted (store rebuilt from cases/)");
  if (not_adopted)
    notes.push_back(plural(not_adopted, "result file") +
                    " not adopted (damaged or not of this plan)");
  if (rec.retried_failed) notes.push_back(std::to_string(rec.retried_failed) + " failed to retry");
  std::string note;
  for (std::size_t i = 0; i < notes.size(); ++i) note += (i ? "; " : " (") + notes[i];
  if (!notes.empty()) note += ")";
  return note;
}

}  // namespace

PendingWork prepare_pending(CampaignStore& store, const CampaignPlan& plan,
                            const RunOptions& options) {
  const SyncReport sync = store.sync(plan);
  std::printf(
      "campaign %s: %zu cases; %lld new or changed since the last run, %lld already known, "
      "%lld no longer in the campaign%s\n",
      plan.name.c_str(), plan.cases.size(), static_cast<long long>(sync.added),
      static_cast<long long>(sync.kept), static_cast<long long>(sync.retired),
      sync.config_changed ? " (campaign file edited)" : "");
  remove_stale(options.out_dir);
  const std::int64_t adopted = adopt_interrupted(store, options.out_dir);
  const RecoverReport rec =
      store.recover(options.out_dir, options.retry_failed,
                    options.verify ? ResumeCheck::checksum : ResumeCheck::stat);
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < rec.requeued.size() && i < kListed; ++i)
    std::printf("re-queued %s: %s\n", rec.requeued[i].first.c_str(),
                rec.requeued[i].second.c_str());
  if (rec.requeued.size() > kListed)
    std::printf("re-queued %zu more (dicamp status lists them)\n", rec.requeued.size() - kListed);
  const auto [from_files, not_adopted] = adopt_result_files(store, plan, options.out_dir);
  PendingWork w;
  w.ids = store.pending_in_plan();
  if (options.limit >= 0 && static_cast<std::size_t>(options.limit) < w.ids.size())
    w.ids.resize(static_cast<std::size_t>(options.limit));
  w.before = store.counts();
  w.reset_note = recovery_note(adopted, rec, from_files, not_adopted);
  return w;
}

}  // namespace dicamp::campaign::run_detail
