// Long tier (CTest label `long`, `scripts/test --long`; ~1 min): the reference campaign killed at
// random moments, sixteen times in a row, then resumed to the end. Checks: resumes lose nothing (a
// case done at any kill is still done, with the same checksum, its file never rewritten), redo
// nothing (every case ran to an outcome exactly once: attempts = 1), SIGTERM during an HDF5 write
// lets that write finish and exits cleanly, and the finished results equal an uninterrupted run's
// bit for bit.
//
// The campaign is configs/probe_fatigue.toml with fewer levels (sea states 3 and 5, headings
// 0/90/180, one speed, one weight, aligned wind, misalignment 0/30 deg) and 30 s cases: 54
// combinations, 42 cases with the study's aircraft, ship, phases, templates, derived channels
// and limits. launch_1 and recovery_2 (brakes on, rotor stopped) are one case where the
// misalignment axis does not apply or sets its default 0, and so are launch_2 and recovery_1
// (rotor turning): 12 combinations merge (6 before model revision 6, when a table left out and
// one spelt out at its defaults were two cases).
//
// The kill schedule is drawn from a seed printed in the test log; DICAMP_KILL_SEED=<n>
// replays the same schedule (kill kinds, case counts, delays; the moments themselves still
// depend on the machine's speed).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <regex>
#include <thread>

#include "campaign/io/campaign_store.hpp"
#include "campaign_support.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
using Clock = std::chrono::steady_clock;

namespace {

// configs/probe_fatigue.toml cut down to 42 short cases; every edit must match exactly once, so
// an edit of the reference campaign that breaks the derivation fails here loudly.
std::string soak_campaign(const std::string& dir) {
  std::string t = slurp(source_path("configs/probe_fatigue.toml"));
  auto sub = [&t](const std::string& pattern, const std::string& replacement) {
    const std::regex re(pattern);
    const auto n =
        std::distance(std::sregex_iterator(t.begin(), t.end(), re), std::sregex_iterator());
    EXPECT_EQ(n, 1) << "probe_fatigue.toml changed: '" << pattern << "' matches " << n << " times";
    t = std::regex_replace(t, re, replacement);
  };
  sub("duration_s = 10000\\.0", "duration_s = 30.0");
  sub("ramp_s = 20\\.0", "ramp_s = 5.0");
  sub("\"aircraft/", std::string("\"").append(source_path("configs/aircraft/")));
  sub("\"ships/", std::string("\"").append(source_path("configs/ships/")));
  sub("values = \\[\"3\", \"4\", \"5\"\\]\np = \\[0\\.45, 0\\.35, 0\\.20\\]",
      "values = [\"3\", \"5\"]\np = [0.6, 0.4]");
  sub("values = \\[0, 15, 30, 45, 60, 75, 90, 105, 120, 135, 150, 165, 180\\]",
      "values = [0, 90, 180]");
  sub("values = \\[0, 5, 10, 15, 20, 25, 30\\]\np = \\[[^\\]]*\\]", "values = [10]\np = [1.0]");
  sub("name = \"maximum\"\np = 0\\.75\n\\[\\[axis\\.levels\\]\\]\nname = \"minimum_landing\"\np = "
      "0\\.25\n"
      "set = \\{ \"operation\\.mass_kg\" = 8000\\.0 \\}\n",
      "name = \"maximum\"\np = 1.0\n");
  sub("name = \"aligned\"\np = 0\\.50\n\\[\\[axis\\.levels\\]\\]\nname = \"plus_30\"\np = 0\\.25\n"
      "set = \\{ \"wind\\.offset_deg\" = 30\\.0 \\}\n\\[\\[axis\\.levels\\]\\]\nname = "
      "\"minus_30\"\np = 0\\.25\n"
      "set = \\{ \"wind\\.offset_deg\" = -30\\.0 \\}\n",
      "name = \"aligned\"\np = 1.0\n");
  sub("values = \\[0, 30, -30\\]\np = \\[0\\.8, 0\\.1, 0\\.1\\]",
      "values = [0, 30]\np = [0.8, 0.2]");
  const std::string path = dir + "/probe_fatigue_soak.toml";
  write_text(path, t);
  return path;
}

// `dicamp run` in the background, stdout and stderr to `log`.
pid_t spawn_run(const std::string& campaign, const std::string& out, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    std::vector<std::string> args{"run", campaign, "--out", out, "--jobs", "2"};
    std::vector<char*> argv{const_cast<char*>(DICAMP_EXE)};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(DICAMP_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int finished_files(const std::string& out) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(out + "/cases", ec))
    n += e.path().extension() == ".h5" &&
         e.path().filename().string().find(".tmp-") == std::string::npos;
  return n;
}

// The case id of a result file that process `pid` is writing (its temporary <id>.h5.tmp-<pid>-<n>
// in cases/; any pid when 0), or "". A killed run's temporaries stay until the next run starts.
std::string writing(const std::string& out, pid_t pid = 0) {
  const std::string mark = pid ? ".tmp-" + std::to_string(pid) + "-" : ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(out + "/cases", ec)) {
    const std::string n = e.path().filename().string();
    if (n.find(mark) != std::string::npos) return n.substr(0, n.find('.'));
  }
  return {};
}

struct FileFacts {
  ino_t inode = 0;
  std::int64_t mtime_ns = 0, size = 0;
  bool operator==(const FileFacts&) const = default;
};

std::map<std::string, FileFacts> committed_files(const std::string& out) {
  std::map<std::string, FileFacts> m;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(out + "/cases", ec)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp-") != std::string::npos || e.path().extension() != ".h5") continue;
    struct stat st {};
    if (::stat(e.path().c_str(), &st) != 0) continue;
    m[n] = {st.st_ino,
            static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec,
            st.st_size};
  }
  return m;
}

struct Row {
  std::string status, checksum;
  int attempts = 0;
};

std::map<std::string, Row> store_rows(const std::string& out) {
  std::map<std::string, Row> m;
  // A kill before the run created its store (an "early" kill under the sanitizers, whose start-up
  // is slower) leaves no rows, not an error.
  if (!dicamp::campaign::CampaignStore::exists(out)) return m;
  dicamp::campaign::CampaignStore store(out);
  for (const auto& r : store.cases()) m[r.id] = {r.status, r.checksum, r.attempts};
  return m;
}

enum class Kill { after_cases, early, in_write, term_in_write };
const char* kill_name(Kill k) {
  switch (k) {
    case Kill::after_cases:
      return "SIGKILL after cases";
    case Kill::early:
      return "SIGKILL early";
    case Kill::in_write:
      return "SIGKILL in an HDF5 write";
    case Kill::term_in_write:
      return "SIGTERM in an HDF5 write";
  }
  return "?";
}

}  // namespace

TEST(CampaignKillLong, ProbeFatigueKilledAtRandomMomentsResumesToTheUninterruptedResults) {
  const std::string dir = scratch_dir("campaign_kill_long");
  const std::string campaign = soak_campaign(dir);
  ASSERT_FALSE(HasFailure());

  std::uint32_t seed = 20240611;
  if (const char* s = std::getenv("DICAMP_KILL_SEED"))
    seed = static_cast<std::uint32_t>(std::strtoul(s, nullptr, 10));
  std::cout << "kill schedule seed " << seed << " (DICAMP_KILL_SEED=" << seed << " replays it)\n";
  RecordProperty("kill_seed", static_cast<int>(seed));
  std::mt19937 rng(seed);

  const auto t_ref = Clock::now();
  const auto ref = run_dicamp("run '" + campaign + "' --out '" + dir + "/ref' --jobs 2");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const auto ref_rows = store_rows(dir + "/ref");
  ASSERT_EQ(ref_rows.size(), 42u);
  std::cout << "uninterrupted run: " << std::chrono::duration<double>(Clock::now() - t_ref).count()
            << " s\n";

  // Sixteen kills in a row: each kind four times, shuffled. An early kill lands in start-up
  // (planning, store sync, recovery, adoption) or the first cases of that run.
  std::vector<Kill> schedule;
  for (Kill k : {Kill::after_cases, Kill::early, Kill::in_write, Kill::term_in_write})
    for (int i = 0; i < 4; ++i) schedule.push_back(k);
  std::shuffle(schedule.begin(), schedule.end(), rng);

  const std::string out = dir + "/out";
  std::map<std::string, Row> done_at_kill;         // rows done or failed at some kill
  std::map<std::string, FileFacts> files_at_kill;  // result files in place at some kill
  std::map<Kill, int> landed;
  int round = 0;
  bool finished = false;
  for (Kill kind : schedule) {
    ++round;
    const std::string log = dir + "/round" + std::to_string(round) + ".log";
    const int before = finished_files(out);
    const int more = std::uniform_int_distribution<int>(2, 8)(rng);
    const int delay_us =
        std::uniform_int_distribution<int>(0, kind == Kill::early ? 400000 : 30000)(rng);
    const pid_t pid = spawn_run(campaign, out, log);
    const auto t0 = Clock::now();
    int status = 0;
    bool exited = false;
    std::string target_case;  // the case being written when a write was hit
    auto alive = [&] {
      if (!exited && waitpid(pid, &status, WNOHANG) == pid) exited = true;
      return !exited && Clock::now() - t0 < std::chrono::seconds(60);
    };
    if (kind == Kill::after_cases) {
      while (alive() && finished_files(out) < before + more)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    } else if (kind == Kill::early) {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    } else {  // after a random delay, the next moment a result file is being written
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      while (alive() && (target_case = writing(out, pid)).empty())
        std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    const int sig = kind == Kill::term_in_write ? SIGTERM : SIGKILL;
    if (!exited) ::kill(pid, sig);
    if (!exited) waitpid(pid, &status, 0);
    const std::string log_text = slurp(log);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {  // ran to the end before the kill
      std::cout << "round " << round << " (" << kill_name(kind)
                << "): the campaign finished first\n";
      finished = true;
      break;
    }
    if (sig == SIGTERM) {
      ASSERT_TRUE(WIFEXITED(status)) << "SIGTERM must end the run cleanly, not kill it:\n"
                                     << log_text;
      EXPECT_EQ(WEXITSTATUS(status), 1) << log_text;
      EXPECT_NE(log_text.find("stopped by signal 15"), std::string::npos) << log_text;
    } else {
      ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << log_text;
    }
    if (!target_case.empty()) ++landed[kind];
    if (kind == Kill::after_cases || kind == Kill::early) ++landed[kind];

    // Nothing lost, nothing redone so far: every case done at an earlier kill is still done
    // with the same checksum and attempt count, and its file was not rewritten.
    const auto rows = store_rows(out);
    const auto files = committed_files(out);
    for (const auto& [id, was] : done_at_kill) {
      ASSERT_TRUE(rows.count(id)) << id;
      EXPECT_EQ(rows.at(id).status, was.status) << "round " << round << ": " << id << " lost\n"
                                                << log_text;
      EXPECT_EQ(rows.at(id).checksum, was.checksum)
          << "round " << round << ": " << id << " rewritten";
      EXPECT_EQ(rows.at(id).attempts, was.attempts)
          << "round " << round << ": " << id << " run again\n"
          << log_text;
    }
    for (const auto& [name, was] : files_at_kill) {
      ASSERT_TRUE(files.count(name)) << "round " << round << ": " << name << " disappeared\n"
                                     << log_text;
      EXPECT_TRUE(files.at(name) == was)
          << "round " << round << ": " << name << " was written again\n"
          << log_text;
    }
    // SIGTERM while a result was being written: that write finished and the case is recorded.
    if (sig == SIGTERM && !target_case.empty()) {
      ASSERT_TRUE(rows.count(target_case)) << target_case;
      EXPECT_EQ(rows.at(target_case).status, ref_rows.at(target_case).status)
          << "round " << round << ": case " << target_case << " was being written at the SIGTERM\n"
          << log_text;
    }
    for (const auto& [id, r] : rows)
      if (r.status == "done" || r.status == "failed") done_at_kill.emplace(id, r);
    for (const auto& [name, f] : files) files_at_kill.emplace(name, f);
    std::cout << "round " << round << ": " << kill_name(kind)
              << (target_case.empty() ? "" : " of case " + target_case) << " after "
              << std::chrono::duration<double>(Clock::now() - t0).count() << " s; "
              << done_at_kill.size() << "/42 done or failed, " << files.size() << " result files\n";
    if (HasFatalFailure()) return;
  }
  if (!finished) {
    // Every kind of kill landed at least once as intended (a kill "in a write" that found no
    // temporary before the run ended would test nothing).
    for (Kill k : {Kill::after_cases, Kill::early, Kill::in_write, Kill::term_in_write})
      EXPECT_GE(landed[k], 1) << kill_name(k) << " never landed";
  }

  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  std::cout << "final resume: " << resumed.out;
  expect_same_results(dir + "/ref", out);
  const auto rows = store_rows(out);
  ASSERT_EQ(rows.size(), ref_rows.size());
  for (const auto& [id, r] : rows) {
    EXPECT_EQ(r.status, ref_rows.at(id).status) << id;
    EXPECT_EQ(r.attempts, 1) << id << ": every case runs to an outcome exactly once";
  }
  for (const auto& [id, was] : done_at_kill) {
    EXPECT_EQ(rows.at(id).checksum, was.checksum) << id;
    EXPECT_EQ(rows.at(id).attempts, was.attempts) << id;
  }
  const auto files = committed_files(out);
  for (const auto& [name, was] : files_at_kill)
    EXPECT_TRUE(files.count(name) && files.at(name) == was) << name;
  EXPECT_EQ(files.size(), 42u);
  EXPECT_TRUE(writing(out).empty()) << "a temporary was left behind";
  EXPECT_FALSE(fs::exists(out + "/.scratch"));
}
