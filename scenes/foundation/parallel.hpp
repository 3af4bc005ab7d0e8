// The project's one parallel-for: a small pool of std::threads that runs fn(0..n-1) with indices
// handed out dynamically, the calling thread included. Callers keep results deterministic by
// writing result i only from fn(i) (never depending on which thread ran it or when).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace multinav {

/// The most threads any option may ask for (0 asks for all cores).
inline constexpr int kMaxThreads = 256;

/// `requested` > 0, else the hardware's thread count (at least 1).
int resolve_threads(int requested);

class ThreadPool {
 public:
  /// `threads` in total, the calling thread included (0: all cores); starts threads - 1 workers,
  /// which wait between calls (a run plans every interval on the same pool).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Runs fn(0..n-1) on every thread of the pool and returns when all have finished. Rethrows the
  /// first exception (lowest index). Not reentrant: call it from one thread at a time. With
  /// n <= threads(), indices are handed out one at a time, so every index gets a thread of its
  /// own and they may wait for each other (the Box2D executor's two roles rely on this).
  void parallel_for(int n, const std::function<void(int)>& fn);
  /// CPU time the workers (not the calling thread) spent inside parallel_for so far [s].
  double worker_cpu_seconds() const;

 private:
  void work_loop();
  void run_indices();

  std::vector<std::thread> workers_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  // The current call (guarded by mutex_ except next_, which the threads share under it too).
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  int next_ = 0;
  long generation_ = 0;
  int busy_ = 0;
  bool quit_ = false;
  int error_index_ = 0;
  std::exception_ptr error_;
  double worker_cpu_ = 0.0;
};

/// Runs fn(0..n-1) on up to `threads` threads (the calling thread included) of a pool made for
/// this call. Rethrows the first exception (lowest index) after all have finished.
void parallel_for(int n, int threads, const std::function<void(int)>& fn);

}  // namespace multinav
