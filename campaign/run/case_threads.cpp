#include "campaign/run/case_threads.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <utility>

#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/signals.hpp"

namespace dicamp::campaign::run_detail {

const PlannedCase* find_case(const CampaignPlan& plan, const std::string& id) {
  auto it = std::lower_bound(plan.cases.begin(), plan.cases.end(), id,
                             [](const PlannedCase& c, const std::string& v) { return c.id < v; });
  return it != plan.cases.end() && it->id == id ? &*it : nullptr;
}

int resolve_jobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc ? static_cast<int>(hc) : 1;
}

void CaseQueue::add(const std::vector<std::string>& ids) {
  {
    std::lock_guard l(m_);
    ids_.insert(ids_.end(), ids.begin(), ids.end());
  }
  cv_.notify_all();
}

void CaseQueue::close() {
  {
    std::lock_guard l(m_);
    closed_ = true;
  }
  cv_.notify_all();
}

std::vector<std::string> CaseQueue::close_and_take_waiting() {
  std::vector<std::string> out;
  {
    std::lock_guard l(m_);
    closed_ = true;
    out.assign(ids_.begin(), ids_.end());
    ids_.clear();
  }
  cv_.notify_all();
  return out;
}

std::optional<std::string> CaseQueue::take() {
  std::unique_lock l(m_);
  while (ids_.empty() && !closed_ && !g_stop.load()) cv_.wait_for(l, std::chrono::milliseconds(50));
  if (ids_.empty() || g_stop.load()) return std::nullopt;
  std::string id = std::move(ids_.front());
  ids_.pop_front();
  ++busy_;
  return id;
}

void CaseQueue::post(Report r) {
  std::lock_guard l(m_);
  --busy_;
  reports_.push_back(std::move(r));
}

std::vector<Report> CaseQueue::drain() {
  std::lock_guard l(m_);
  return std::exchange(reports_, {});
}

std::size_t CaseQueue::waiting() const {
  std::lock_guard l(m_);
  return ids_.size();
}

std::size_t CaseQueue::busy() const {
  std::lock_guard l(m_);
  return static_cast<std::size_t>(busy_);
}

std::size_t CaseQueue::wanted(int jobs) const {
  std::lock_guard l(m_);
  const std::size_t j = static_cast<std::size_t>(jobs),
                    have = ids_.size() + static_cast<std::size_t>(busy_);
  return closed_ || ids_.size() >= j || have >= 2 * j ? 0 : 2 * j - have;
}

namespace {

void run_queued_cases(const CampaignPlan& plan, const std::string& out, CaseQueue& q) {
  while (const std::optional<std::string> id = q.take()) {
    Report r;
    r.id = *id;
    const PlannedCase* c = find_case(plan, *id);
    try {
      if (c) {
        r.o = run_planned_case(plan, *c, out, &g_stop);
      } else {
        r.o.termination = "error";
        r.o.error = "this rank's plan has no such case (campaign file differs between ranks?)";
      }
    } catch (const CaseCancelled&) {
      r.kind = Report::cancelled;
    } catch (const OutputError& e) {
      r.kind = Report::output_error;
      r.what = e.what();
    }
    q.post(std::move(r));
  }
}

}  // namespace

CaseThreads::CaseThreads(const CampaignPlan& plan, const std::string& out, CaseQueue& q, int jobs)
    : q_(q), thread_([this, &plan, &out, &q, jobs] {
        tbb::task_arena arena(jobs);
        arena.execute([&] {
          tbb::parallel_for(
              0, jobs, [&](int) { run_queued_cases(plan, out, q); }, tbb::simple_partitioner());
        });
        done_.store(true);
      }) {}

CaseThreads::~CaseThreads() {
  (void)q_.close_and_take_waiting();
  thread_.join();
}

void Backoff::idle() {
  std::this_thread::sleep_for(std::chrono::microseconds(us_));
  us_ = std::min(us_ * 2, 5000);
}

}  // namespace dicamp::campaign::run_detail
