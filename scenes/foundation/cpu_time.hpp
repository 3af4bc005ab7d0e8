// CPU time of the calling thread: what planning and physics cost, independent of other threads.
#pragma once

#include <time.h>

namespace multinav {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace multinav
