// CPU seconds (user + system, getrusage) for benchmarks that report CPU time beside wall time:
// on a shared machine the wall time of a case counts the other work too, its CPU time does not.
#pragma once

#include <sys/resource.h>

namespace dicamp::test {

inline double rusage_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}
// This thread's CPU time (a case computed on the calling thread).
inline double thread_cpu_s() { return rusage_seconds(RUSAGE_THREAD); }
// The whole process's, every thread (a campaign run on several jobs).
inline double process_cpu_s() { return rusage_seconds(RUSAGE_SELF); }

}  // namespace dicamp::test
