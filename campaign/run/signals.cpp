#include "campaign/run/signals.hpp"

namespace dicamp::campaign::run_detail {

extern "C" void on_stop_signal(int sig) {
  g_stop.store(true);
  g_signal.store(sig);
  ::signal(sig, SIG_DFL);  // a second signal ends the process at once
}

SignalGuard::SignalGuard() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

SignalGuard::~SignalGuard() {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

void FatalStop::raise(const std::string& what) {
  {
    std::lock_guard l(m_);
    if (what_.empty()) what_ = what;
  }
  g_stop.store(true);
}

std::string FatalStop::what() const {
  std::lock_guard l(m_);
  return what_;
}

}  // namespace dicamp::campaign::run_detail
