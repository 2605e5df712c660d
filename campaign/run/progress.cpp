#include "campaign/run/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "core/number_text.hpp"

namespace dicamp::campaign::run_detail {

Progress::Progress(std::int64_t total, std::int64_t done_before)
    : total_(total), base_(done_before), tty_(isatty(STDERR_FILENO) != 0), t0_(Clock::now()) {
  thread_ = std::thread([this] { loop(); });
}

void Progress::stop() {
  {
    std::lock_guard l(m_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
  if (tty_) std::fputc('\n', stderr);
}

void Progress::print() {
  const double el = seconds_since(t0_);
  const std::int64_t d = done_ + failed_;
  const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
  const std::int64_t left = total_ - base_ - d;
  const std::string eta =
      rate > 0 ? core::fixed_text(static_cast<double>(left) / rate, 0) + " s" : std::string("?");
  std::fprintf(stderr, "%s%lld/%lld done, %lld failed, %s cases/s, ETA %s%s", tty_ ? "\r" : "",
               static_cast<long long>(base_ + done_), static_cast<long long>(total_),
               static_cast<long long>(failed_.load()), core::fixed_text(rate, 2).c_str(),
               eta.c_str(), tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::loop() {
  std::unique_lock l(m_);
  const auto period = tty_ ? std::chrono::seconds(1) : std::chrono::seconds(60);
  while (!cv_.wait_for(l, period, [this] { return stopping_; })) print();
  if (tty_) print();
}

}  // namespace dicamp::campaign::run_detail
