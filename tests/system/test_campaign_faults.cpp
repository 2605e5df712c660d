// `dicamp run` when the output cannot be written: an unwritable output folder, a full disk
// (real ENOSPC on a small tmpfs, real EFBIG from write() under RLIMIT_FSIZE) hitting the HDF5
// result files or the SQLite store, and result files corrupted or truncated behind the store's
// back. In every case the run stops with a message naming the file and the OS reason, marks
// nothing failed or done that is not, and a later run finishes with results equal to an
// uninterrupted run.
//
// Privileges: the RLIMIT_FSIZE and "folder is a file" checks need none. The tmpfs and read-only
// bind-mount checks need CAP_SYS_ADMIN; they run in a private mount namespace of the test
// process (nothing is mounted for anyone else, and the mounts vanish with the process) and are
// skipped, with the reason, where that is not permitted.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include "campaign/io/campaign_store.hpp"
#include "campaign_support.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
using dicamp::campaign::CampaignStore;

namespace {

// (No std::regex in this file: GCC 12 reports false -Wmaybe-uninitialized in <regex> under the
// sanitizer preset.)
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

int ran_count(const std::string& out) {
  const auto at = out.find("\nran ");
  return at == std::string::npos ? -1 : std::atoi(out.c_str() + at + 5);
}

// The first line of `text` that starts with `prefix` ("" if none).
std::string line_starting(const std::string& text, const std::string& prefix) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    if (text.compare(at, prefix.size(), prefix) == 0) return text.substr(at, end - at);
    at = end + 1;
  }
  return {};
}

// Runs `dicamp args...` with RLIMIT_FSIZE = limit_bytes and SIGXFSZ ignored, so that a write
// past the limit fails with EFBIG ("File too large") instead of killing the process.
CliResult run_dicamp_fsize_limited(const std::vector<std::string>& args, rlim_t limit_bytes,
                                   const std::string& log_base) {
  const std::string out = log_base + ".out", err = log_base + ".err";
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) _exit(126);
    dup2(o, STDOUT_FILENO);
    dup2(e, STDERR_FILENO);
    struct rlimit rl {};
    getrlimit(RLIMIT_FSIZE, &rl);
    rl.rlim_cur = limit_bytes;
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(125);
    ::signal(SIGXFSZ, SIG_IGN);  // the ignored disposition survives execv
    std::vector<char*> argv{const_cast<char*>(DICAMP_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DICAMP_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CliResult r;
  r.exit_code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// A private mount namespace for this test process (once): "" when it works, else the reason.
const std::string& private_mounts() {
  static const std::string reason = [] {
    if (::unshare(CLONE_NEWNS) != 0)
      return std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
    if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
      return std::string("mount --make-rprivate /: ") + std::strerror(errno);
    return std::string();
  }();
  return reason;
}

// Unmounts `dir` when it goes out of scope (also when an assertion returns early).
struct MountGuard {
  std::string dir;
  ~MountGuard() {
    if (!dir.empty()) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

struct StoreFacts {
  std::int64_t done = 0, failed = 0, running = 0, pending = 0;
  std::map<std::string, int> attempts;
};

StoreFacts store_facts(const std::string& dir) {
  CampaignStore store(dir);
  StoreFacts f;
  const auto c = store.counts();
  f.done = c.done;
  f.failed = c.failed;
  f.running = c.running;
  f.pending = c.pending;
  for (const auto& r : store.cases()) f.attempts[r.id] = r.attempts;
  return f;
}

// The resume after a fault: it exits 0, every one of the 12 cases ends done after exactly one
// attempt (none computed twice), and the results equal the uninterrupted run's.
void expect_resume_completes_once(const std::string& campaign, const std::string& out,
                                  const std::string& ref) {
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  expect_same_results(ref, out);
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.done, 12);
  for (const auto& [id, n] : f.attempts) EXPECT_EQ(n, 1) << id;
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> t;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir + "/cases", ec))
    if (contains(e.path().filename().string(), ".tmp-")) t.push_back(e.path().string());
  return t;
}

// A 12-case campaign (4 headings x 3 speeds of 1 s after a 3 s ramp-in); `all_series` stores
// every channel's time series, which makes each result file ~200 kB instead of ~36 kB.
std::string write_campaign(const std::string& dir, bool all_series = false) {
  std::string text = tiny_campaign("faults", 4, 3);
  const std::string series = "timeseries_channels = \"gear.nose.oleo.force\"";
  if (all_series) text.replace(text.find(series), series.size(), "timeseries_channels = \"*\"");
  const std::string path = dir + (all_series ? "/big.toml" : "/c.toml");
  write_text(path, text);
  return path;
}

// The uninterrupted run every faulty one is compared with.
std::string reference_run(const std::string& dir, const std::string& campaign) {
  const std::string ref = dir + "/ref";
  const auto r = run_dicamp("run '" + campaign + "' --out '" + ref + "' --jobs 2");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return ref;
}

}  // namespace

TEST(CampaignFaults, OutputFolderInsideARegularFileFailsNamingThePathAndReason) {
  const std::string dir = scratch_dir("faults_parent_file");
  const std::string campaign = write_campaign(dir);
  write_text(dir + "/blocker", "not a folder\n");
  const auto r = run_dicamp("run '" + campaign + "' --out '" + dir + "/blocker/out'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, dir + "/blocker/out")) << r.err;
  EXPECT_TRUE(contains(r.err, "Not a directory")) << r.err;
  EXPECT_EQ(slurp(dir + "/blocker"), "not a folder\n");
  const auto ok = run_dicamp("run '" + campaign + "' --out '" + dir + "/out'");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_EQ(ran_count(ok.out), 12);
}

// The cases/ folder of a half-finished campaign is replaced by a regular file: the run stops
// before touching the store, and once the folder is back the campaign resumes where it was.
TEST(CampaignFaults, CasesFolderReplacedByAFileStopsAndTheStoreStaysResumable) {
  const std::string dir = scratch_dir("faults_cases_file");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  const auto part = run_dicamp("run '" + campaign + "' --out '" + out + "' --limit 3");
  ASSERT_EQ(ran_count(part.out), 3) << part.out << part.err;
  fs::rename(out + "/cases", out + "/cases.away");
  write_text(out + "/cases", "in the way\n");
  const auto r = run_dicamp("run '" + campaign + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, out + "/cases")) << r.err;
  EXPECT_TRUE(contains(r.err, "File exists") || contains(r.err, "Not a directory")) << r.err;
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.done, 3);
  EXPECT_EQ(f.failed, 0);
  EXPECT_EQ(f.running, 0);
  fs::remove(out + "/cases");
  fs::rename(out + "/cases.away", out + "/cases");
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(ran_count(resumed.out), 9) << resumed.out;
  expect_same_results(ref, out);
}

// cases/ read-only (a read-only bind mount: permission bits do not stop root): the run stops at
// the first result it cannot create instead of marking every case failed; then the whole
// output folder read-only: the store cannot be written, the run stops before any case. After
// the mounts are gone the campaign finishes as if nothing had happened.
TEST(CampaignFaults, ReadOnlyOutputStopsTheRunAndLeavesTheStoreResumable) {
  if (!private_mounts().empty()) GTEST_SKIP() << "no private mount namespace: " << private_mounts();
  const std::string dir = scratch_dir("faults_read_only");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  const auto part = run_dicamp("run '" + campaign + "' --out '" + out + "' --limit 3");
  ASSERT_EQ(ran_count(part.out), 3) << part.out << part.err;

  auto read_only = [](const std::string& path, MountGuard& guard) {
    if (::mount(path.c_str(), path.c_str(), nullptr, MS_BIND, nullptr) != 0)
      return std::string("bind mount: ") + std::strerror(errno);
    guard.dir = path;
    if (::mount(nullptr, path.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0)
      return std::string("read-only remount: ") + std::strerror(errno);
    return std::string();
  };
  {
    MountGuard guard;
    if (const std::string why = read_only(out + "/cases", guard); !why.empty()) GTEST_SKIP() << why;
    const auto r = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_TRUE(contains(r.err, out + "/cases/")) << r.err;
    EXPECT_TRUE(contains(r.err, "Read-only file system")) << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 4) << "one message, not one per case:\n"
                                                               << r.err;
    EXPECT_LE(ran_count(r.out), 0) << r.out;
  }
  StoreFacts f = store_facts(out);
  EXPECT_EQ(f.done, 3);
  EXPECT_EQ(f.failed, 0) << "a case that could not be written is not a failed case";
  EXPECT_EQ(f.running, 0);
  {
    MountGuard guard;
    if (const std::string why = read_only(out, guard); !why.empty()) GTEST_SKIP() << why;
    const auto r = run_dicamp("run '" + campaign + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    // The first thing a run writes is the folder's lock (campaign/io/folder_lock.hpp), then the
    // store: either is named with the OS reason.
    EXPECT_TRUE(contains(r.err, out + "/.dicamp-lock") || contains(r.err, out + "/campaign.sqlite"))
        << r.err;
    EXPECT_TRUE(contains(r.err, "read-only") || contains(r.err, "Read-only")) << r.err;
  }
  f = store_facts(out);
  EXPECT_EQ(f.done, 3);
  EXPECT_EQ(f.failed + f.running, 0);
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(ran_count(resumed.out), 9) << resumed.out;
  expect_same_results(ref, out);
}

// Result files bigger than RLIMIT_FSIZE: HDF5's writes fail with EFBIG. The run must stop at
// the first such case (not mark all twelve failed), leave no temporary and no case done or
// failed, and exit cleanly (HDF5 used to crash at exit after a failed close).
TEST(CampaignFaults, ResultFileWriteFailureStopsTheRunAndTheResumeFinishes) {
  const std::string dir = scratch_dir("faults_efbig_h5");
  const std::string campaign = write_campaign(dir, true);
  const std::string ref = reference_run(dir, campaign);
  ASSERT_GT(fs::file_size(ref + "/cases/" + result_files(ref).front()), 150000u);
  const std::string out = dir + "/out";
  // 128 kB: room for the store (~60 kB of WAL by the first result) but not for one result file.
  const auto r = run_dicamp_fsize_limited({"run", campaign, "--out", out, "--jobs", "2"},
                                          128 * 1024, dir + "/limited");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "File too large")) << r.err;
  const auto named = r.err.find(out + "/cases/");  // out/cases/<2 hex>/<16 hex digits>.h5.tmp-...
  EXPECT_TRUE(named != std::string::npos && r.err.compare(named + out.size() + 26, 3, ".h5") == 0)
      << r.err;
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 4) << "one message, not one per case:\n"
                                                             << r.err;
  EXPECT_TRUE(temporaries(out).empty());
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.failed, 0) << "a case that could not be written is not a failed case";
  EXPECT_EQ(f.done, 0);
  EXPECT_EQ(f.running, 0);
  EXPECT_EQ(result_files(out).size(), 0u) << "nothing half-written left as a result";
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(ran_count(resumed.out), 12) << resumed.out;
  expect_same_results(ref, out);
  for (const auto& [id, n] : store_facts(out).attempts) EXPECT_EQ(n, 1) << id;
}

// The store's WAL outgrows RLIMIT_FSIZE while the ~36 kB result files still fit: SQLite's
// writes fail with EFBIG (SQLITE_IOERR; a full disk gives SQLITE_FULL, see the tmpfs test).
TEST(CampaignFaults, StoreWriteFailureStopsTheRunAndTheResumeRedoesNothing) {
  const std::string dir = scratch_dir("faults_efbig_sqlite");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  const auto r = run_dicamp_fsize_limited({"run", campaign, "--out", out, "--jobs", "1"},
                                          100 * 1024, dir + "/limited");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, out + "/campaign.sqlite")) << r.err;
  EXPECT_TRUE(contains(r.err, "File too large")) << r.err;
  EXPECT_TRUE(temporaries(out).empty());
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.failed, 0);
  EXPECT_GT(f.done, 0) << "the limit should leave room for a few cases";
  EXPECT_LT(f.done, 12);
  // A result renamed into place before the store could record it is adopted on resume, not
  // computed again.
  expect_resume_completes_once(campaign, out, ref);
}

// A real full disk: the output folder is a 320 kB tmpfs, full after a few cases (here a result
// file hits ENOSPC first). Growing the tmpfs frees the space.
TEST(CampaignFaults, FullDiskStopsTheRunAndAResumeAfterFreeingSpaceFinishes) {
  if (!private_mounts().empty()) GTEST_SKIP() << "no private mount namespace: " << private_mounts();
  const std::string dir = scratch_dir("faults_enospc");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  fs::create_directories(out);
  MountGuard guard;
  if (::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=320k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs: " << std::strerror(errno);
  guard.dir = out;
  const auto r = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
  EXPECT_TRUE(contains(r.err, out + "/")) << r.err;
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 4) << "one message, not one per case:\n"
                                                             << r.err;
  EXPECT_TRUE(temporaries(out).empty());
  ASSERT_EQ(::mount("tmpfs", out.c_str(), "tmpfs", MS_REMOUNT, "size=16m"), 0)
      << std::strerror(errno);
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.failed, 0);
  EXPECT_LT(f.done, 12) << "the disk should have filled up before the end";
  expect_resume_completes_once(campaign, out, ref);
}

// The store alone on a full disk (a 128 kB tmpfs holds the output folder, a roomy one its
// cases/): SQLite's WAL cannot grow, SQLITE_FULL. The run stops with SQLite's and the OS's
// reason, and after the space is freed the resume finishes, computing no case twice.
TEST(CampaignFaults, FullDiskUnderTheStoreStopsTheRunAndTheResumeFinishes) {
  if (!private_mounts().empty()) GTEST_SKIP() << "no private mount namespace: " << private_mounts();
  const std::string dir = scratch_dir("faults_sqlite_full");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  fs::create_directories(out);
  MountGuard store_disk, cases_disk;
  if (::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=128k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs: " << std::strerror(errno);
  store_disk.dir = out;
  fs::create_directories(out + "/cases");
  ASSERT_EQ(::mount("tmpfs", (out + "/cases").c_str(), "tmpfs", 0, "size=16m"), 0)
      << std::strerror(errno);
  cases_disk.dir = out + "/cases";
  const auto r = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, out + "/campaign.sqlite")) << r.err;
  EXPECT_TRUE(contains(r.err, "database or disk is full, No space left on device")) << r.err;
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 4) << "one message, not one per case:\n"
                                                             << r.err;
  ASSERT_EQ(::mount("tmpfs", out.c_str(), "tmpfs", MS_REMOUNT, "size=16m"), 0)
      << std::strerror(errno);
  const StoreFacts f = store_facts(out);
  EXPECT_EQ(f.failed, 0);
  EXPECT_LT(f.done, 12) << "the store's disk should have filled up before the end";
  expect_resume_completes_once(campaign, out, ref);
}

// Bytes flipped in the middle of one result file and another cut to half its length: the
// resume finds both by checksum, says which and why, re-runs exactly those two, and the
// results equal the uninterrupted run's.
TEST(CampaignFaults, CorruptedAndTruncatedResultFilesAreFoundAndReRun) {
  const std::string dir = scratch_dir("faults_corrupt");
  const std::string campaign = write_campaign(dir);
  const std::string ref = reference_run(dir, campaign);
  const std::string out = dir + "/out";
  const auto first = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const auto files = result_files(out);
  ASSERT_EQ(files.size(), 12u);
  const std::string corrupted = files[3], truncated = files[8];
  {
    const std::string p = out + "/cases/" + corrupted;
    std::string bytes = slurp(p);
    for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 16; ++i)
      bytes[i] = static_cast<char>(~bytes[i]);
    write_text(p, bytes);
    ASSERT_EQ(fs::file_size(p), bytes.size());
    fs::resize_file(out + "/cases/" + truncated, fs::file_size(out + "/cases/" + truncated) / 2);
  }
  const std::string id_c = fs::path(corrupted).stem().string(),
                    id_t = fs::path(truncated).stem().string();
  // --limit 0: find them and re-queue them, run nothing; the log and `status` say which and why.
  const auto scan = run_dicamp("run '" + campaign + "' --out '" + out + "' --limit 0");
  EXPECT_TRUE(contains(line_starting(scan.out, "re-queued " + id_c + ": "), "fails its checksum"))
      << scan.out;
  EXPECT_TRUE(contains(line_starting(scan.out, "re-queued " + id_t + ": "), "is truncated"))
      << scan.out;
  const auto st = run_dicamp("status '" + out + "'");
  EXPECT_NE(st.out.find("10 done, 0 failed, 0 running, 2 pending"), std::string::npos) << st.out;
  EXPECT_TRUE(contains(line_starting(st.out, "pending " + id_c + ": "), "fails its checksum"))
      << st.out;
  EXPECT_TRUE(contains(line_starting(st.out, "pending " + id_t + ": "), "is truncated")) << st.out;
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(ran_count(resumed.out), 2) << resumed.out;
  expect_same_results(ref, out);
  for (const auto& [id, n] : store_facts(out).attempts)
    EXPECT_EQ(n, id == id_c || id == id_t ? 2 : 1) << id;
  const auto again = run_dicamp("run '" + campaign + "' --out '" + out + "'");
  EXPECT_EQ(ran_count(again.out), 0) << again.out;
}
