// `dicamp run` in one process, the launch checks, and the run's start and end shared with MPI
// rank 0 (mpi_dispatch.cpp). The pieces: result_writer (the case's HDF5 result), case_run (one
// case), case_threads (the TBB threads of a process), dispatcher (rank 0's store and hand-out),
// store_recovery (what a run resumes from), progress, signals.
#include "campaign/run/campaign_run.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "campaign/io/folder_lock.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/run/dispatcher.hpp"
#include "campaign/run/run_session.hpp"
#include "campaign/run/store_recovery.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {

namespace run_detail {

void create_output_folder(const std::string& out) {
  const std::string cases = (fs::path(out) / result_schema::kCasesFolder).string();
  std::error_code ec;
  fs::create_directories(cases, ec);
  if (ec) throw OutputError(cases + ": cannot create the output folder: " + ec.message());
}

StoreCounts close_run(CampaignStore& store, std::int64_t run, FatalStop& fatal,
                      const Progress& progress, Clock::time_point t0, const std::string& where) {
  StoreCounts after;
  const bool stopped = g_stop.load();
  try {
    after = store.counts();
    store.end_run(run, !fatal.what().empty() ? "output error"
                       : stopped             ? "stopped"
                       : after.failed        ? "failed cases"
                                             : "ok");
  } catch (const std::exception& e) {
    fatal.raise(e.what());
  }
  std::printf(
      "ran %lld cases in %.1f s (%lld failed)%s; store: %lld/%lld done, %lld failed, %lld "
      "pending\n",
      static_cast<long long>(progress.done() + progress.failed()), seconds_since(t0),
      static_cast<long long>(progress.failed()), where.c_str(), static_cast<long long>(after.done),
      static_cast<long long>(after.total), static_cast<long long>(after.failed),
      static_cast<long long>(after.pending));
  std::fflush(stdout);
  return after;
}

int report_fatal(const std::string& what, const std::string& out) {
  std::fprintf(
      stderr,
      "dicamp run: stopped: %s\n"
      "dicamp run: no case was marked failed for it; free space or fix the folder, then run "
      "`dicamp run` on %s again to resume\n",
      what.c_str(), out.c_str());
  return 1;
}

}  // namespace run_detail

int run_campaign(const CampaignPlan& plan, const RunOptions& options) {
  using namespace run_detail;
  const std::string& out = options.out_dir;
  create_output_folder(out);
  const FolderLock lock(out, options.command);  // before anything in the folder is touched
  CampaignStore store(out);
  const PendingWork work = prepare_pending(store, plan, options);
  const std::vector<std::string>& ids = work.ids;
  const StoreCounts& before = work.before;
  const int jobs = resolve_jobs(options.jobs);
  std::printf("store: %lld done, %lld failed, %lld to run now%s; %d threads\n",
              static_cast<long long>(before.done), static_cast<long long>(before.failed),
              static_cast<long long>(ids.size()), work.reset_note.c_str(), jobs);
  std::fflush(stdout);

  SignalGuard signals;
  const std::int64_t run = store.begin_run(1, jobs);
  const auto t0 = Clock::now();
  Progress progress(before.total, before.done + before.failed);
  FatalStop fatal;
  Dispatcher d(store, out, ids, fatal, progress);
  dispatch(d, plan, out, jobs, nullptr);
  progress.stop();
  const bool stopped = g_stop.load();
  const StoreCounts after = close_run(store, run, fatal, progress, t0, "");
  if (const std::string what = fatal.what(); !what.empty()) return report_fatal(what, out);
  if (stopped) {
    std::printf("stopped by signal %d: run `dicamp run` on %s again to resume\n", g_signal.load(),
                out.c_str());
    return 1;
  }
  return after.failed || after.pending ? 1 : 0;
}

LaunchInfo launch_info() {
  auto tasks = [](const char* var) {
    const char* v = std::getenv(var);
    return v && *v ? std::atoi(v) : 0;
  };
  LaunchInfo l;
  if (const int n = tasks("OMPI_COMM_WORLD_SIZE")) {
    l = {n, "mpirun (OMPI_COMM_WORLD_SIZE=" + std::to_string(n) + ")", true};
  } else if (const int n = tasks("PMI_SIZE")) {
    l = {n, "the PMI launcher (PMI_SIZE=" + std::to_string(n) + ", e.g. MPICH's hydra)", true};
  } else if (const int n = tasks("SLURM_STEP_NUM_TASKS")) {
    // srun: MPI is wired up only through PMIx (--mpi=pmix) or PMI-2 (--mpi=pmi2).
    const bool wired = std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
    l = {n, "srun (SLURM_STEP_NUM_TASKS=" + std::to_string(n) + ")", wired};
  }
  return l;
}

void check_launch(const LaunchInfo& l) {
  if (l.tasks <= 1) return;
  if (!l.mpi_wired)
    throw InputError(
        l.launcher + " started " + std::to_string(l.tasks) +
        " tasks without MPI wire-up (no PMIx or PMI in the environment): each task would run the "
        "whole campaign alone. Use `srun --mpi=pmix` (Debian's OpenMPI speaks PMIx only) or "
        "mpirun, "
        "or one task with --cpus-per-task for the threads");
#ifndef DICAMP_HAVE_MPI
  throw InputError(
      l.launcher + " started " + std::to_string(l.tasks) +
      " tasks, but this dicamp is built without MPI: each would run the whole campaign alone");
#endif
}

// Launched by mpirun with more than one rank (OpenMPI sets OMPI_COMM_WORLD_SIZE; PMI-based
// launchers such as srun set PMI_SIZE / PMIX_RANK).
bool mpi_launched() { return launch_info().tasks > 1; }

#ifndef DICAMP_HAVE_MPI
int run_campaign_mpi(const CampaignPlan& plan, const RunOptions& options) {
  return run_campaign(plan, options);
}
#endif

}  // namespace dicamp::campaign
