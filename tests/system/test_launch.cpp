// Launch detection (issue "Scale-out that is right on a real cluster"): a launcher that starts N
// tasks MPI cannot join (srun without --mpi=pmix: no PMIx or PMI in the environment) is refused
// on every task with exit 2 before anything is written, instead of N copies of the campaign
// racing on one store. One task (srun -n 1, or no launcher) runs as usual.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;

TEST(Launch, SrunTasksWithoutMpiWireUpAreRefused) {
  const std::string dir = scratch_dir("launch_srun");
  write_text(dir + "/c.toml", tiny_campaign("launch", 2, 1, 1.0));
  // What srun -n 3 without --mpi=pmix gives each task: Slurm's variables, no PMIX_RANK.
  const auto r = run_dicamp("run '" + dir + "/c.toml' --out '" + dir + "/out'", DICAMP_TEST_TMP,
                            "env -u PMIX_RANK -u PMI_RANK -u PMI_SIZE -u OMPI_COMM_WORLD_SIZE "
                            "SLURM_STEP_NUM_TASKS=3 SLURM_PROCID=1");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("srun (SLURM_STEP_NUM_TASKS=3) started 3 tasks without MPI wire-up"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--mpi=pmix"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing may be written";
  // One task: a normal run.
  const auto one = run_dicamp(
      "run '" + dir + "/c.toml' --out '" + dir + "/out'", DICAMP_TEST_TMP,
      "env -u PMIX_RANK -u PMI_RANK -u PMI_SIZE -u OMPI_COMM_WORLD_SIZE SLURM_STEP_NUM_TASKS=1");
  EXPECT_EQ(one.exit_code, 0) << one.out << one.err;
}
