// `dicamp run` under MPI: every rank runs cases with its TBB threads; rank 0 also owns the store
// and hands out ids in chunks (MpiRemotes) to the ranks that ask. Results go straight from each
// rank to the shared output folder. Only the main thread of a rank calls MPI.
#ifdef DICAMP_HAVE_MPI

#define OMPI_SKIP_MPICXX 1  // the C API only (the deprecated C++ bindings need libmpi_cxx)
#include <mpi.h>

#include <cstdio>
#include <cstdlib>

#include "campaign/io/folder_lock.hpp"
#include "campaign/run/campaign_run.hpp"
#include "campaign/run/dispatcher.hpp"
#include "campaign/run/run_session.hpp"
#include "campaign/run/store_recovery.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {

using namespace run_detail;

namespace {

constexpr int kTagRequest = 1, kTagReply = 2;

void send_text(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string recv_text(int source, int tag, int* from) {
  MPI_Status st;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = st.MPI_SOURCE;
  return s;
}

std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> f;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find('\t', a);
    f.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return f;
}

std::string no_tabs(std::string s) {
  for (char& c : s)
    if (c == '\t') c = ' ';
  return s;
}

// Reports as lines of text (tabs separate the fields; an error text has its tabs replaced):
//   D <id> <ok> <termination> <wall_s> <result_file> <checksum> <error>   finished
//   C <id>  abandoned (a signal)      U <id>  handed out, never started
//   F <id> <what>  its result could not be written (rank 0 stops handing out)
std::string report_line(const Report& r) {
  switch (r.kind) {
    case Report::finished: {
      return "D\t" + r.id + "\t" + (r.o.ok ? "1" : "0") + "\t" + no_tabs(r.o.termination) + "\t" +
             core::number_text(r.o.wall_s) + "\t" + r.o.result_file + "\t" + r.o.checksum + "\t" +
             no_tabs(r.o.error);
    }
    case Report::cancelled:
      return "C\t" + r.id;
    case Report::unstarted:
      return "U\t" + r.id;
    case Report::output_error:
      return "F\t" + r.id + "\t" + no_tabs(r.what);
  }
  return {};
}

// The reports as lines after the request's first line.
void append_reports(std::string& body, const std::vector<Report>& reports) {
  for (const Report& r : reports) {
    body += '\n';
    body += report_line(r);
  }
}

Report parse_report(const std::string& line) {
  const auto f = split_tabs(line);
  Report r;
  r.id = f.size() > 1 ? f[1] : "";
  if (f[0] == "D" && f.size() >= 8) {
    r.o.ok = f[2] == "1";
    r.o.termination = f[3];
    r.o.wall_s = std::atof(f[4].c_str());
    r.o.result_file = f[5];
    r.o.checksum = f[6];
    r.o.error = f[7];
  } else if (f[0] == "C") {
    r.kind = Report::cancelled;
  } else if (f[0] == "F" && f.size() >= 3) {
    r.kind = Report::output_error;
    r.what = f[2];
  } else {
    r.kind = Report::unstarted;
  }
  return r;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < s.size()) {
    const std::size_t b = s.find('\n', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

// The other ranks, from rank 0: each sends "W <n>" (wants up to n ids) or "B" (done) as its
// first line, then its reports; each W gets one reply, "M" (more to come), "E" (no more ids)
// or "S" (stop: no more, and return the waiting ones), followed by the ids. A rank has at most
// one request in flight, so a reply is never missed and rank 0 never waits on a rank.
class MpiRemotes final : public Remotes {
 public:
  explicit MpiRemotes(int size) : alive_(size - 1) {}
  bool serve(Dispatcher& d) override {
    bool any = false;
    int flag = 0;
    MPI_Status st;
    while (MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS &&
           flag) {
      int from = 0;
      const std::vector<std::string> lines =
          split_lines(recv_text(st.MPI_SOURCE, kTagRequest, &from));
      any = true;
      std::vector<Report> reports;
      for (std::size_t i = 1; i < lines.size(); ++i)
        if (!lines[i].empty()) reports.push_back(parse_report(lines[i]));
      d.record(std::move(reports));
      if (lines.empty() || lines[0] == "B") {
        --alive_;
        continue;
      }
      const std::size_t n = static_cast<std::size_t>(std::max(0L, std::atol(lines[0].c_str() + 1)));
      const std::vector<std::string> ids = n ? d.hand_out(n) : std::vector<std::string>{};
      std::string reply = g_stop.load() ? "S" : d.exhausted() ? "E" : "M";
      for (const auto& id : ids) reply += "\n" + id;
      send_text(reply, from, kTagReply);
    }
    return any;
  }
  bool all_done() const override { return alive_ == 0; }

 private:
  int alive_;
};

// A rank other than 0: its case threads fed with the ids rank 0 hands out, its reports sent
// back in batches (with its next request, or at least every 50 ms).
void serve_cases_for_rank0(const CampaignPlan& plan, const std::string& out, int jobs) {
  CaseQueue q;
  CaseThreads threads(plan, out, q, jobs);
  Backoff backoff;
  std::vector<Report> outbox;
  bool ended = false, in_flight = false, stopped = false;
  auto last_send = Clock::now();
  auto unstarted = [&](std::vector<std::string> ids) {
    for (std::string& id : ids) outbox.push_back({Report::unstarted, std::move(id), {}, {}});
  };
  while (true) {
    const bool threads_done = threads.done();
    bool worked = false;
    for (Report& r : q.drain()) outbox.push_back(std::move(r)), worked = true;
    if (g_stop.load() && !stopped) {  // this rank's own signal, also after rank 0's "E"
      unstarted(q.close_and_take_waiting());
      ended = stopped = true;
    }
    int flag = 0;
    if (in_flight &&
        MPI_Iprobe(0, kTagReply, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE) == MPI_SUCCESS && flag) {
      std::vector<std::string> lines = split_lines(recv_text(0, kTagReply, nullptr));
      in_flight = false;
      worked = true;
      const std::string head = lines.empty() ? "S" : lines[0];
      std::vector<std::string> ids(lines.size() > 1 ? lines.begin() + 1 : lines.end(), lines.end());
      if (head == "S" || ended) {
        unstarted(std::move(ids));
        unstarted(q.close_and_take_waiting());
        ended = true;
      } else {
        q.add(ids);
        if (head == "E") {
          q.close();
          ended = true;
        }
      }
    }
    if (!in_flight) {
      std::string body;
      if (threads_done && ended) {
        append_reports(body, outbox);
        send_text("B" + body, 0, kTagRequest);
        break;
      }
      const std::size_t want = ended ? 0 : q.wanted(jobs);
      const bool flush =
          !outbox.empty() && (outbox.size() >= 32 || ended ||
                              Clock::now() - last_send >= std::chrono::milliseconds(50));
      if (want > 0 || flush) {
        append_reports(body, outbox);
        outbox.clear();
        std::string request(1, 'W');  // not "W" + ...: GCC 12 -O3 warns falsely (-Wrestrict)
        request += std::to_string(want);
        request += body;
        send_text(request, 0, kTagRequest);
        in_flight = true;
        last_send = Clock::now();
        worked = true;
      }
    }
    if (worked)
      backoff.worked();
    else
      backoff.idle();
  }
}

// Rank 0: the store, the hand-out to every rank (its own case threads included), the summary.
int run_rank0(const CampaignPlan& plan, const RunOptions& options, int size, int jobs) {
  const std::string& out = options.out_dir;
  create_output_folder(out);
  const FolderLock lock(out, options.command);  // rank 0 alone: the others never touch the store
  CampaignStore store(out);
  const PendingWork work = prepare_pending(store, plan, options);
  const std::vector<std::string>& ids = work.ids;
  const StoreCounts& before = work.before;
  std::printf(
      "store: %lld done, %lld failed, %lld to run now%s; mpi: %d ranks x %d threads (rank 0 "
      "hands out cases and runs them too)\n",
      static_cast<long long>(before.done), static_cast<long long>(before.failed),
      static_cast<long long>(ids.size()), work.reset_note.c_str(), size, jobs);
  std::fflush(stdout);
  const std::int64_t run = store.begin_run(size, jobs);
  const auto t0 = Clock::now();
  Progress progress(before.total, before.done + before.failed);
  FatalStop fatal;
  Dispatcher d(store, out, ids, fatal, progress);
  MpiRemotes remotes(size);
  const double cpu0 = thread_cpu_seconds();
  dispatch(d, plan, out, jobs, &remotes);
  const double dispatch_cpu = thread_cpu_seconds() - cpu0;
  progress.stop();
  // Rank 0's own load: its main thread (store, MPI), apart from the case threads it also runs.
  std::printf("rank 0: %s; its dispatching thread used %.2f s of CPU\n", d.rate_text().c_str(),
              dispatch_cpu);
  const bool stopped = g_stop.load();
  const StoreCounts after =
      close_run(store, run, fatal, progress, t0, " on " + std::to_string(size) + " ranks");
  int code = 0;
  if (const std::string what = fatal.what(); !what.empty())
    code = report_fatal(what, out);
  else if (stopped)
    std::printf("stopped by signal %d: submit the same job again to resume\n", g_signal.load());
  if (code == 0) code = stopped || after.failed || after.pending ? 1 : 0;
  return code;
}

}  // namespace

// Every rank runs cases; rank 0 also owns the store and hands out ids in chunks (MpiRemotes).
// Results go straight from each rank to the shared output folder.
int run_campaign_mpi(const CampaignPlan& plan, const RunOptions& options) {
  const LaunchInfo launch = launch_info();
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Only the main thread calls MPI (the case threads post to a queue): FUNNELED is enough.
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw RunError("MPI provides thread level " + std::to_string(provided) +
                   ", dicamp needs MPI_THREAD_FUNNELED: use an MPI built with thread support");
  }
  // The launcher and MPI must agree on the task count, or each task would be a campaign alone.
  if (size != launch.tasks) {
    MPI_Finalize();
    throw InputError(launch.launcher + " started " + std::to_string(launch.tasks) +
                     " tasks but MPI sees " + std::to_string(size) + ": refusing to run " +
                     std::to_string(launch.tasks) +
                     " copies of the campaign (srun needs --mpi=pmix with Debian's OpenMPI)");
  }
  const int jobs = resolve_jobs(options.jobs);
  SignalGuard signals;
  int code = 0;
  if (rank == 0)
    code = run_rank0(plan, options, size, jobs);
  else
    serve_cases_for_rank0(plan, options.out_dir, jobs);
  MPI_Finalize();
  return code;
}

}  // namespace dicamp::campaign

#endif  // DICAMP_HAVE_MPI
