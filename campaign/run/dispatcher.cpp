#include "campaign/run/dispatcher.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "campaign/run/result_writer.hpp"
#include "core/number_text.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign::run_detail {

std::vector<std::string> Dispatcher::hand_out(std::size_t n) {
  std::vector<std::string> out;
  if (g_stop.load()) return out;
  if (next_ == 0 && n > 0) first_out_ = Clock::now();
  while (out.size() < n && next_ < ids_.size()) {
    const std::string& id = ids_[next_];
    const std::string f = result_path(out_, id);
    std::error_code ec;
    fs::remove(f, ec);
    if (ec) {
      fatal_.raise(f + ": cannot remove the previous result: " + ec.message());
      break;
    }
    out.push_back(id);
    ++next_;
  }
  try {
    store_.mark_running_many(out);
  } catch (const std::exception& e) {
    fatal_.raise(e.what());
    out.clear();  // the rows stay pending: nothing was handed out
  }
  return out;
}

void Dispatcher::record(std::vector<Report>&& reports) {
  if (!reports.empty()) last_in_ = Clock::now();
  for (Report& r : reports) {
    if (r.kind == Report::finished) {
      if (finished_.empty() && back_.empty()) first_ = Clock::now();
      progress_.count(r.o.ok);
      if (!r.o.ok)
        std::fprintf(stderr, "%scase %s failed (%s): %s\n", isatty(STDERR_FILENO) ? "\n" : "",
                     r.id.c_str(), r.o.termination.c_str(), r.o.error.c_str());
      finished_.push_back(
          {r.id, r.o.ok, r.o.termination, r.o.error, r.o.wall_s, r.o.result_file, r.o.checksum});
      continue;
    }
    if (r.kind == Report::output_error) fatal_.raise(r.what);
    if (finished_.empty() && back_.empty()) first_ = Clock::now();
    back_.push_back(r.id);  // abandoned, unstarted or unwritable: pending again
  }
}

void Dispatcher::commit(bool force) {
  const std::size_t n = finished_.size() + back_.size();
  if (n == 0 || (!force && n < 256 && Clock::now() - first_ < std::chrono::milliseconds(50)))
    return;
  try {
    store_.finish_many(finished_);
    store_.mark_pending_many(back_);
  } catch (const std::exception& e) {
    fatal_.raise(e.what());
  }
  finished_.clear();
  back_.clear();
}

std::string Dispatcher::rate_text() const {
  const double s = std::chrono::duration<double>(last_in_ - first_out_).count();
  return std::to_string(next_) + " cases handed out, the last reported " + core::fixed_text(s, 2) +
         " s after the first went out (" +
         core::fixed_text(s > 0 ? static_cast<double>(next_) / s : 0.0, 0) + " cases/s)";
}

void dispatch(Dispatcher& d, const CampaignPlan& plan, const std::string& out, int jobs,
              Remotes* remotes) {
  CaseQueue local;
  CaseThreads threads(plan, out, local, jobs);
  Backoff backoff;
  bool closed = false, stopped = false;
  while (true) {
    const bool threads_done = threads.done();
    bool worked = remotes && remotes->serve(d);
    if (std::vector<Report> r = local.drain(); !r.empty()) {
      d.record(std::move(r));
      worked = true;
    }
    if (g_stop.load() && !stopped) {  // also after the last hand-out: ids may still wait
      std::vector<Report> back;
      for (std::string& id : local.close_and_take_waiting())
        back.push_back({Report::unstarted, std::move(id), {}, {}});
      d.record(std::move(back));
      closed = stopped = true;
    } else if (!closed) {
      if (const std::size_t n = local.wanted(jobs); n > 0) {
        const std::vector<std::string> ids = d.hand_out(n);
        local.add(ids);
        worked = worked || !ids.empty();
      }
      if (d.exhausted()) {
        local.close();
        closed = true;
      }
    }
    d.commit(false);
    if (threads_done && (!remotes || remotes->all_done())) break;
    if (worked)
      backoff.worked();
    else
      backoff.idle();
  }
  d.commit(true);
}

}  // namespace dicamp::campaign::run_detail
