// `dicamp plan / run / status` end to end: determinism across thread counts, kill and resume,
// re-running only edited cases, failed cases, MPI, and a corpus of broken campaign files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <thread>

#include "campaign/io/h5_io.hpp"
#include "campaign_support.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

// Starts `dicamp args...` in the background (output discarded); returns its pid.
pid_t spawn_dicamp(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv{const_cast<char*>(DICAMP_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DICAMP_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int ran_count(const std::string& out) {
  std::smatch m;
  if (std::regex_search(out, m, std::regex("ran (\\d+) cases"))) return std::stoi(m[1]);
  return -1;
}

// The quick-start campaign with its cases shortened 6x, so the determinism check stays fast.
std::string short_quickstart(const std::string& dir) {
  std::string text = slurp(source_path("configs/quickstart.toml"));
  text = std::regex_replace(text, std::regex("duration_s = 120.0"), "duration_s = 4.0");
  text = std::regex_replace(text, std::regex("ramp_s = 10.0"), "ramp_s = 2.0");
  // (append, not operator+ on a literal: GCC 12 reports a false -Wrestrict for the latter)
  text = std::regex_replace(text, std::regex("\"aircraft/"),
                            std::string("\"").append(source_path("configs/aircraft/")));
  text = std::regex_replace(text, std::regex("\"ships/"),
                            std::string("\"").append(source_path("configs/ships/")));
  const std::string path = dir + "/quickstart_short.toml";
  write_text(path, text);
  return path;
}

}  // namespace

TEST(CliCampaign, PlanReportsCountsWeightsAndWritesTheCaseTable) {
  const std::string dir = scratch_dir("campaign_plan");
  const auto r = run_dicamp("plan '" + source_path("configs/quickstart.toml") + "' --list '" + dir +
                            "/cases.csv' --no-calibrate");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("combinations 84, distinct cases 84, weight sum 1.000000000000"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("traverse                 300.0           28 1.000000000000"),
            std::string::npos)
      << r.out;
  const std::string csv = slurp(dir + "/cases.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 85);
  const auto p =
      run_dicamp("plan '" + source_path("configs/probe_fatigue.toml") + "' --no-calibrate");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("weight sum 1.0000000000"), std::string::npos) << p.out;
}

// The estimate comes from CPU time (not wall time) of the run's engine on a fixed random sample
// of the campaign: shard 0 of cases / 20, the sample scripts/projection runs whole. Which cases
// and how many are the same on every machine; the seconds are not, so only their form is held.
TEST(CliCampaign, PlanEstimatesFromTheCpuTimeOfAFixedSample) {
  const auto r = run_dicamp("plan '" + source_path("configs/quickstart.toml") + "' --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;  // 84 cases: 84 / 20 = 4 shards
  ASSERT_TRUE(std::regex_search(
      r.out, m,
      std::regex("calibration: 3 cases of shard 0/4, CPU ([0-9.]+) ms set-up per case and "
                 "([0-9.e+-]+) s per 1000 simulated s")))
      << r.out;
  EXPECT_GT(std::stod(m[1]), 0.0);
  EXPECT_GT(std::stod(m[2]), 0.0);
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("estimated run time [0-9.]+ CPU hours: [0-9.]+ (s|min|h|days) on 2 free")))
      << r.out;
}

TEST(CliCampaign, ResultsAreIdenticalForOneAndTwoThreads) {
  const std::string dir = scratch_dir("campaign_determinism");
  const std::string campaign = short_quickstart(dir);
  // The 2 s ramp-in of the shortened campaign can tip an unbraked aircraft over in a case or
  // two (which ones depends on the wave seeds): failed cases are results too (exit 1), and
  // they must be the same ones on one thread and on two.
  const auto a = run_dicamp("run '" + campaign + "' --out '" + dir + "/j1' --jobs 1");
  ASSERT_TRUE(a.exit_code == 0 || a.exit_code == 1) << a.out << a.err;
  const auto b = run_dicamp("run '" + campaign + "' --out '" + dir + "/j2' --jobs 2");
  ASSERT_EQ(b.exit_code, a.exit_code) << b.out << b.err;
  EXPECT_EQ(ran_count(a.out), 84);
  expect_same_results(dir + "/j1", dir + "/j2");
  const auto s1 = run_dicamp("status '" + dir + "/j1'");
  const auto s2 = run_dicamp("status '" + dir + "/j2'");
  EXPECT_EQ(s2.exit_code, s1.exit_code);  // 1 where some failed
  const std::regex counts("([0-9]+) done, ([0-9]+) failed");
  std::smatch m1, m2;
  ASSERT_TRUE(std::regex_search(s1.out, m1, counts)) << s1.out;
  ASSERT_TRUE(std::regex_search(s2.out, m2, counts)) << s2.out;
  EXPECT_EQ(m1.str(0), m2.str(0));
  EXPECT_EQ(std::stoi(m2[1]) + std::stoi(m2[2]), 84) << s2.out;
}

TEST(CliCampaign, KilledThreeTimesAndResumedEqualsAnUninterruptedRun) {
  const std::string dir = scratch_dir("campaign_kill");
  const std::string campaign = dir + "/c100.toml";
  write_text(campaign, tiny_campaign("kill100", 10, 10));
  const auto ref = run_dicamp("run '" + campaign + "' --out '" + dir + "/ref' --jobs 2");
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;

  // Three kills at random moments: once a random number of cases has finished (so that every
  // kill lands mid-run whatever the machine's load), plus a random delay of up to 40 ms.
  const std::string out = dir + "/killed";
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(0, 40000);
  const int targets[3] = {std::uniform_int_distribution<int>(5, 25)(rng),
                          std::uniform_int_distribution<int>(35, 55)(rng),
                          std::uniform_int_distribution<int>(65, 85)(rng)};
  auto finished = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(out + "/cases", ec))
      if (e.path().extension() == ".h5") ++n;
    return n;
  };
  int kills = 0;
  for (int target : targets) {
    const pid_t pid = spawn_dicamp({"run", campaign, "--out", out, "--jobs", "2"});
    const auto t0 = std::chrono::steady_clock::now();
    while (finished() < target && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    if (::kill(pid, SIGKILL) == 0) ++kills;
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status)) << "run ended before the kill at " << target << " cases";
  }
  EXPECT_EQ(kills, 3);
  const auto resumed = run_dicamp("run '" + campaign + "' --out '" + out + "' --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_GT(ran_count(resumed.out), 0) << "the kills should have left work to resume";
  EXPECT_LT(ran_count(resumed.out), 100) << "the killed runs should have finished some cases";
  expect_same_results(dir + "/ref", out);
  // Every case done exactly once in the store; no temporaries or scratch left.
  const auto st = run_dicamp("status '" + out + "' --cases");
  EXPECT_NE(st.out.find("100 cases: 100 done, 0 failed, 0 running, 0 pending"), std::string::npos)
      << st.out;
  EXPECT_EQ(result_files(out).size(), 100u);
  for (const auto& f : result_files(out)) EXPECT_EQ(f.find(".tmp-"), std::string::npos) << f;
  EXPECT_FALSE(fs::exists(out + "/.scratch"));
}

TEST(CliCampaign, SigtermStopsCleanlyAndTheRunResumes) {
  const std::string dir = scratch_dir("campaign_sigterm");
  const std::string campaign = dir + "/c.toml";
  write_text(campaign, tiny_campaign("term", 6, 5, 3.0));
  const pid_t pid = spawn_dicamp({"run", campaign, "--out", dir + "/out", "--jobs", "2"});
  const auto t0 = std::chrono::steady_clock::now();  // signal once a few cases are done
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    std::error_code ec;
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir + "/out/cases", ec))
      n += e.path().extension() == ".h5";
    if (n >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));  // handled: a clean exit, not death by signal
  const auto st = run_dicamp("status '" + dir + "/out'");
  EXPECT_NE(st.out.find("0 running"), std::string::npos) << st.out;
  const auto r = run_dicamp("run '" + campaign + "' --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(result_files(dir + "/out").size(), 30u);
}

TEST(CliCampaign, EditingOneLevelRerunsOnlyTheAffectedCases) {
  const std::string dir = scratch_dir("campaign_edit");
  const std::string campaign = dir + "/c.toml";
  write_text(campaign, tiny_campaign("edit", 4, 3));
  const auto a = run_dicamp("run '" + campaign + "' --out '" + dir + "/out'");
  ASSERT_EQ(a.exit_code, 0) << a.out << a.err;
  EXPECT_EQ(ran_count(a.out), 12);
  std::string text = slurp(campaign);
  text = std::regex_replace(text, std::regex("values = \\[0, 2, 4\\]"), "values = [0, 2, 5]");
  write_text(campaign, text);
  const auto b = run_dicamp("run '" + campaign + "' --out '" + dir + "/out'");
  ASSERT_EQ(b.exit_code, 0) << b.out << b.err;
  EXPECT_EQ(ran_count(b.out), 4) << b.out;
  EXPECT_NE(
      b.out.find(
          "4 new or changed since the last run, 8 already known, 4 no longer in the campaign"),
      std::string::npos)
      << b.out;
}

TEST(CliCampaign, ADivergingCaseIsMarkedFailedAndTheOthersFinish) {
  const std::string dir = scratch_dir("campaign_diverge");
  const std::string campaign = dir + "/c.toml";
  write_text(campaign,
             tiny_campaign("diverge", 3, 1, 1.0,
                           "[[axis]]\nname = \"solver_budget\"\nwhen = { heading = \"10\" }\n"
                           "[[axis.levels]]\nname = \"starved\"\np = 1.0\n"
                           "set = { \"solver.max_steps\" = 10 }\n"));
  const auto r = run_dicamp("run '" + campaign + "' --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("failed (max_steps)"), std::string::npos) << r.err;
  const auto st = run_dicamp("status '" + dir + "/out'");
  EXPECT_NE(st.out.find("2 done, 1 failed"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("(max_steps, 1 attempts)"), std::string::npos) << st.out;
  EXPECT_EQ(result_files(dir + "/out").size(), 3u);  // the failed case keeps its partial summary
  // --retry-failed runs it again (and it fails again, deterministically).
  const auto again = run_dicamp("run '" + campaign + "' --out '" + dir + "/out' --retry-failed");
  EXPECT_EQ(ran_count(again.out), 1) << again.out;
}

TEST(CliCampaign, MpiRunEqualsTheSingleProcessRun) {
  if (const std::string why = mpirun_unavailable(); !why.empty()) GTEST_SKIP() << why;
#ifndef DICAMP_HAVE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  const std::string dir = scratch_dir("campaign_mpi");
  const std::string campaign = dir + "/c.toml";
  write_text(campaign, tiny_campaign("mpi", 5, 4));
  const auto single = run_dicamp("run '" + campaign + "' --out '" + dir + "/single' --jobs 1");
  ASSERT_EQ(single.exit_code, 0) << single.out << single.err;
  const int rc = run_mpirun(
      3, "",
      "'" + std::string(DICAMP_EXE) + "' run '" + campaign + "' --out '" + dir + "/mpi' --jobs 1",
      dir + "/mpi.log");
  const std::string log = slurp(dir + "/mpi.log");
  if (const std::string why = mpirun_unavailable(rc, log); !why.empty()) GTEST_SKIP() << why;
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("3 ranks"), std::string::npos) << log;
  expect_same_results(dir + "/single", dir + "/mpi");
}

// Rank 0 runs cases too (it used to only hand them out): with two ranks of one thread, result
// files come from two processes, and the rank 0 line states its dispatch rate.
TEST(CliCampaign, MpiRankZeroRunsCasesToo) {
  if (const std::string why = mpirun_unavailable(); !why.empty()) GTEST_SKIP() << why;
#ifndef DICAMP_HAVE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  const std::string dir = scratch_dir("campaign_mpi_rank0");
  const std::string campaign = dir + "/c.toml";
  write_text(campaign, tiny_campaign("mpi0", 4, 2, 20.0));
  const int rc = run_mpirun(
      2, "--bind-to none",
      "'" + std::string(DICAMP_EXE) + "' run '" + campaign + "' --out '" + dir + "/mpi' --jobs 1",
      dir + "/mpi.log");
  const std::string log = slurp(dir + "/mpi.log");
  if (const std::string why = mpirun_unavailable(rc, log); !why.empty()) GTEST_SKIP() << why;
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("rank 0: 8 cases handed out"), std::string::npos) << log;
  std::set<std::int64_t> pids;
  for (const auto& f : result_files(dir + "/mpi"))
    pids.insert(dicamp::campaign::H5Reader(dir + "/mpi/cases/" + f).attr_int("/run", "pid"));
  EXPECT_EQ(pids.size(), 2u) << "result files written by " << pids.size() << " process(es)\n"
                             << log;
}

// Every file in tests/system/data/bad_campaigns/ starts with `# expect: <fragment>`: the run
// must exit 2 with that fragment in its message and leave nothing behind.
TEST(CliCampaign, BrokenCampaignFilesAreRejectedWithFileLineAndKey) {
  const std::string dir = scratch_dir("campaign_bad");
  int n = 0;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(source_path("tests/system/data/bad_campaigns")))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << f;
    const std::string expect = first.substr(10);
    const std::string out = dir + "/" + f.stem().string();
    const auto r = run_dicamp("run '" + f.string() + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << f << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << f << ": expected '" << expect << "' in:\n"
                                                     << r.err;
    EXPECT_FALSE(fs::exists(out)) << f << ": the output folder must not be created";
    ++n;
  }
  EXPECT_GE(n, 20);
}

TEST(CliCampaign, PeakWindowsKeepOnlyTheSamplesAroundEachPeak) {
  const std::string dir = scratch_dir("campaign_windows");
  std::string text = tiny_campaign("windows", 2, 1, 3.0);
  const std::string key = "timeseries_channels = \"gear.nose.oleo.force\"\n";
  text.replace(text.find(key), key.size(),
               key + "peak_window_s = 1.0\npeak_channels = \"gear.nose.oleo.force\"\n");
  write_text(dir + "/c.toml", text);
  const auto r = run_dicamp("run '" + dir + "/c.toml' --out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const auto& f : result_files(dir + "/out")) {
    dicamp::campaign::H5Reader h5(dir + "/out/cases/" + f);
    const auto t = h5.read_doubles("/timeseries/time_s");
    const auto v = h5.read_doubles("/timeseries/gear.nose.oleo.force");
    // 1 s at 10 Hz around the peak: at most 11 samples, and the peak itself among them.
    EXPECT_LE(t.size(), 11u);
    EXPECT_GE(t.size(), 6u);
    const auto names = h5.read_strings("/summary/channel");
    const auto peak = h5.read_doubles("/summary/peak");
    const auto it = std::find(names.begin(), names.end(), "gear.nose.oleo.force");
    ASSERT_NE(it, names.end());
    double best = 0;
    for (double x : v) best = std::max(best, std::abs(x));
    EXPECT_DOUBLE_EQ(best, peak[static_cast<std::size_t>(it - names.begin())]);
    EXPECT_EQ(h5.read_int64s("/timeseries/window").size(), t.size());
  }
  write_text(dir + "/bad.toml", std::regex_replace(text, std::regex("peak_channels = .*\\n"), ""));
  const auto b = run_dicamp("plan '" + dir + "/bad.toml' --no-calibrate");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("campaign.peak_channels"), std::string::npos) << b.err;
}
