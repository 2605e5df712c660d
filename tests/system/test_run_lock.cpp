// Two `dicamp run` on one output folder: the second is refused with exit 2 naming the first
// (host, PID, start, command) and touches nothing; the first finishes as if alone (every case
// once, results equal to a run on its own). Both orders of --jobs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "campaign/io/campaign_store.hpp"
#include "campaign/io/folder_lock.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

// Waits until the first run holds the lock and has started cases (its description is in the
// lock file and a case row is running).
bool wait_for_running(const std::string& out, pid_t pid) {
  for (int i = 0; i < 600; ++i) {
    const std::string lock = slurp(dicamp::campaign::FolderLock::lock_path(out));
    if (lock.find("pid=" + std::to_string(pid)) != std::string::npos &&
        fs::exists(out + "/campaign.sqlite"))
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(RunLock, SecondRunOnOneFolderIsRefusedNamingTheFirst) {
  // 4 cases of 250 s (~0.25 s each in Release, seconds under the sanitizers): the second run
  // starts (~0.1 s) well inside the first. The reference: the same campaign run on its own.
  const std::string base = scratch_dir("run_lock");
  write_text(base + "/c.toml", tiny_campaign("lock", 2, 2, 250.0));
  const auto alone = run_dicamp("run '" + base + "/c.toml' --out '" + base + "/alone' --jobs 2");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  for (const auto& [first_jobs, second_jobs] : {std::pair{2, 1}, std::pair{1, 2}}) {
    SCOPED_TRACE(testing::Message()
                 << "first --jobs " << first_jobs << ", second --jobs " << second_jobs);
    const std::string dir = scratch_dir("run_lock_" + std::to_string(first_jobs));
    write_text(dir + "/c.toml", slurp(base + "/c.toml"));
    const std::string out = dir + "/out";
    const pid_t first = ::fork();
    if (first == 0) {
      const std::string j = std::to_string(first_jobs);
      const std::string c = dir + "/c.toml";
      ::execl(DICAMP_EXE, DICAMP_EXE, "run", c.c_str(), "--out", out.c_str(), "--jobs", j.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ASSERT_TRUE(wait_for_running(out, first)) << "the first run did not start";
    const auto second = run_dicamp("run '" + dir + "/c.toml' --out '" + out + "' --jobs " +
                                   std::to_string(second_jobs));
    EXPECT_EQ(second.exit_code, 2) << second.out << second.err;
    EXPECT_NE(second.err.find("in use by host "), std::string::npos) << second.err;
    EXPECT_NE(second.err.find("PID " + std::to_string(first)), std::string::npos) << second.err;
    EXPECT_NE(second.err.find("dicamp run " + dir + "/c.toml"), std::string::npos) << second.err;
    EXPECT_EQ(wait_exit(first), 0);
    // The first run was not disturbed: every case done after exactly one attempt, and the
    // results equal a run of the same campaign on its own.
    dicamp::campaign::CampaignStore store(out, dicamp::campaign::StoreAccess::read_only);
    for (const auto& r : store.cases()) {
      EXPECT_EQ(r.status, "done") << r.id;
      EXPECT_EQ(r.attempts, 1) << r.id;
    }
    expect_same_results(out, base + "/alone");
  }
}
