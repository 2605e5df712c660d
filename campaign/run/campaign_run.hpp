// `dicamp run`: cases of a planned campaign run in parallel (TBB, one case per task; a case is
// read from the plan in memory, no scratch file), each result written as one HDF5 file
// <out>/cases/<id>.h5 (README "Campaign results") through an AtomicFile, then recorded as done in
// the store. SIGINT/SIGTERM stop cleanly (the running cases are abandoned and go back to pending),
// and so does an output or store write error (OutputError, a failing store); a later run on the
// same folder resumes, adopting the results an interrupted run had already renamed into place.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "core/error.hpp"

namespace dicamp::campaign {

struct CampaignPlan;
struct PlannedCase;

struct CaseOutcome {
  bool ok = false;
  std::string termination;  // core termination name, "input_error" or "error"
  std::string error;        // the reason when not ok
  double wall_s = 0.0;
  std::string result_file;  // relative to the output folder ("" when none was written)
  std::string checksum;
};

// Thrown out of a case when the stop flag is raised (the case is abandoned, not failed).
struct CaseCancelled {};

// The campaign's output cannot be written: a result file cannot be created or
// written (full disk, file too large, read-only or vanished folder). Not the case's fault, so
// the run stops at once (the case goes back to pending) instead of failing case after case.
class OutputError : public RunError {
 public:
  using RunError::RunError;
};

// Runs one case (read from the plan in memory) and writes its result file. Throws CaseCancelled
// when *stop becomes true and OutputError when the result cannot be written; never throws for a
// case failure (input error, divergence: see CaseOutcome).
CaseOutcome run_planned_case(const CampaignPlan& plan, const PlannedCase& c,
                             const std::string& out_dir, const std::atomic<bool>* stop);

// CPU seconds (this thread's clock) of case c through the run's engine, reading, set-up, solver
// and result sink, without the result file, run for at most `duration_s` after its ramp-in, and
// the simulated time it covered. `dicamp plan`'s calibration.
struct CaseCpu {
  double cpu_s = 0.0, simulated_s = 0.0;
};
CaseCpu case_cpu_seconds(const CampaignPlan& plan, const PlannedCase& c, double duration_s);

struct RunOptions {
  std::string out_dir;
  int jobs = 0;  // 0: all cores
  bool retry_failed = false;
  bool verify = false;  // resume: checksum every recorded result (ResumeCheck::checksum)
  int limit = -1;       // run at most this many cases (tests, calibration); -1 all
  // The command line, for the folder lock's holder description (campaign/io/folder_lock.hpp): a
  // second run on the folder is refused with exit 2 naming this one.
  std::string command = "dicamp run";
};

// Returns the CLI exit code: 0 all done, 1 some failed or stopped (a signal, or an output or
// store write error: then the message is on stderr and the folder resumable).
int run_campaign(const CampaignPlan& plan, const RunOptions& options);

// What the environment says about the launcher: OpenMPI's mpirun (OMPI_COMM_WORLD_SIZE),
// a PMI launcher such as MPICH's hydra (PMI_SIZE), or Slurm's srun (SLURM_STEP_NUM_TASKS, wired
// to MPI only with --mpi=pmix or pmi2: PMIX_RANK or PMI_RANK set). tasks 0 = no launcher.
struct LaunchInfo {
  int tasks = 0;
  std::string launcher;
  bool mpi_wired = false;
};
LaunchInfo launch_info();
// Refuses (InputError, exit 2) a launch of N > 1 tasks that MPI cannot join into one campaign:
// no PMIx/PMI wire-up, or a dicamp built without MPI.
void check_launch(const LaunchInfo& launch);

// MPI: rank 0 owns the store and hands out cases on demand; other ranks run them with TBB.
// True when a launcher started several tasks (launch_info().tasks > 1).
bool mpi_launched();
int run_campaign_mpi(const CampaignPlan& plan, const RunOptions& options);

}  // namespace dicamp::campaign
