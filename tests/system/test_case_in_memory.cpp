// A planned case reaches the solver from memory (issue 13): the aircraft and ship files its
// levels resolved are read as text, not written to scratch files and parsed again. So
// nothing temporary is shared between ranks with equal PIDs (PID namespaces, containers, other
// nodes), and a resolved ship keeps the folder its relative paths start from.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "campaign/io/campaign_store.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

namespace {

// Files left in `dir` (recursively).
std::size_t files_in(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (!e.is_directory()) ++n;
  return n;
}

// A frigate with a measured RAO table named relative to its own file, in `dir`/ships and
// `dir`/rao, and a campaign whose two levels change its GM (two resolved ship files).
std::string campaign_on_ship_with_rao_table(const std::string& dir) {
  fs::create_directories(dir + "/ships");
  fs::create_directories(dir + "/rao");
  fs::copy_file(source_path("tests/fuzz/seeds/ship/frigate_with_rao_table.toml"),
                dir + "/ships/frigate.toml");
  fs::copy_file(source_path("tests/fuzz/seeds/rao_csv/frigate_3200t.csv"),
                dir + "/rao/frigate_3200t.csv");
  std::string c = tiny_campaign(
      "inmem", 1, 1, 5.0,
      "[[axis]]\nname = \"gm\"\n"
      "[[axis.levels]]\nname = \"low\"\np = 0.5\nset = { \"ship_file.hull.gm_m\" = 1.2 }\n"
      "[[axis.levels]]\nname = \"high\"\np = 0.5\nset = { \"ship_file.hull.gm_m\" = 1.8 }\n");
  const std::string from = source_path("configs/ships/frigate_3200t.toml");
  c.replace(c.find(from), from.size(), dir + "/ships/frigate.toml");
  write_text(dir + "/c.toml", c);
  return dir + "/c.toml";
}

}  // namespace

// Before: the resolved ship went to a scratch folder, where "../rao/frigate_3200t.csv" named
// nothing ("ship.toml:25: hull.rao_file: no such file"), and plan failed.
TEST(CaseInMemory, ResolvedShipKeepsItsRelativeRaoTable) {
  const std::string dir = scratch_dir("in_memory_rao");
  const std::string c = campaign_on_ship_with_rao_table(dir);
  const auto plan = run_dicamp("plan '" + c + "'");
  ASSERT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  const auto run = run_dicamp("run '" + c + "' --out '" + dir + "/out' --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(result_files(dir + "/out").size(), 2u);
}

// No file is written outside the output folder: TMPDIR stays empty through plan and run.
TEST(CaseInMemory, NoScratchFileAnywhere) {
  const std::string dir = scratch_dir("in_memory_tmp");
  const std::string c = campaign_on_ship_with_rao_table(dir);
  fs::create_directories(dir + "/tmp");
  const auto run = run_dicamp("run '" + c + "' --out '" + dir + "/out' --jobs 2", DICAMP_TEST_TMP,
                              "env TMPDIR='" + dir + "/tmp'");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(files_in(dir + "/tmp"), 0u);
  EXPECT_FALSE(fs::exists(dir + "/out/.scratch"));
}

// Ranks with equal PIDs: each rank in its own PID namespace (`unshare --pid --fork`: every rank
// is PID 1), talking over TCP as ranks on different nodes do (OpenMPI's shared-memory transport
// reads its peers' memory by PID). The levels resolve the ship file, the path that went through
// PID-named scratch files. Every case runs once and the results equal a single-process run
// bit for bit.
TEST(CaseInMemory, RanksWithEqualPidsGiveTheSingleProcessResults) {
  if (const std::string why = mpirun_unavailable(); !why.empty()) GTEST_SKIP() << why;
#ifndef DICAMP_HAVE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  if (std::system("unshare --pid --fork true >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "PID namespaces are not permitted here (unshare --pid)";
  const std::string dir = scratch_dir("in_memory_equal_pids");
  const std::string c = campaign_on_ship_with_rao_table(dir);
  const auto single = run_dicamp("run '" + c + "' --out '" + dir + "/single' --jobs 1");
  ASSERT_EQ(single.exit_code, 0) << single.out << single.err;
  const int rc =
      run_mpirun(3, "--bind-to none --mca btl tcp,self",
                 "unshare --pid --fork sh -c 'echo rank_pid=$$; exec \"" + std::string(DICAMP_EXE) +
                     "\" run \"" + c + "\" --out \"" + dir + "/mpi\" --jobs 1'",
                 dir + "/mpi.log");
  const std::string log = slurp(dir + "/mpi.log");
  if (const std::string why = mpirun_unavailable(rc, log); !why.empty()) GTEST_SKIP() << why;
  ASSERT_EQ(rc, 0) << log;
  // Three ranks, all PID 1 in their namespaces.
  std::size_t ones = 0;
  for (std::size_t p = log.find("rank_pid=1\n"); p != std::string::npos;
       p = log.find("rank_pid=1\n", p + 1))
    ++ones;
  EXPECT_EQ(ones, 3u) << log;
  EXPECT_NE(log.find("3 ranks"), std::string::npos) << log;
  expect_same_results(dir + "/single", dir + "/mpi");
  const dicamp::campaign::CampaignStore store(dir + "/mpi",
                                              dicamp::campaign::StoreAccess::read_only);
  for (const auto& row : store.cases())
    EXPECT_EQ(row.attempts, 1) << row.id << " ran " << row.attempts << " times";
}
