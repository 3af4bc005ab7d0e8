// The project's one parallel-for: a small pool of std::threads that runs fn(0..n-1) with indices
// handed out dynamically, the calling thread included. Callers keep results deterministic by
// writing result i only from fn(i) (never depending on which thread ran it or when).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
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
  /// which wait between calls (a run plans every interval on the same pool): for up to
  /// kSpinSeconds polling, so that the many short calls of an interval's phases start at once,
  /// then asleep in the kernel. A pool with more threads than the hardware has never polls
  /// (polling threads would take the cores from the working ones).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// How long a waiting thread polls before it sleeps [s]. Waking a sleeping thread took about
  /// 50 us on the 2-core machine of docs/performance.md, per call, about 14 calls per interval.
  static constexpr double kSpinSeconds = 200e-6;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Runs fn(0..n-1) on every thread of the pool and returns when all have finished. Rethrows the
  /// first exception (lowest index). Not reentrant: call it from one thread at a time. With
  /// n <= threads(), indices are handed out one at a time, so every index gets a thread of its
  /// own and they may wait for each other (the Box2D executor's two roles rely on this).
  void parallel_for(int n, const std::function<void(int)>& fn);
  /// CPU time the workers (not the calling thread) spent inside parallel_for so far [s]; their
  /// polling between calls is not counted (the calling thread's, inside a call, is its own).
  double worker_cpu_seconds() const;

 private:
  void work_loop();
  void run_indices();
  // Threads of one kind (workers waiting for a call, the caller waiting for the workers) asleep
  // in wait_until, and what they sleep on.
  struct Waiting {
    std::atomic<int> sleepers{0};
    std::condition_variable cv;
  };
  // Waits until done(ticket_) (polling first, then asleep in `waiting`); returns that ticket.
  template <class Done>
  std::uint64_t wait_until(Waiting& waiting, const Done& done);
  // Wakes the threads asleep in `waiting`, after ticket_ changed.
  void wake(Waiting& waiting);

  std::vector<std::thread> workers_;
  // kSpinSeconds, or 0 when the pool has more threads than the hardware.
  double spin_s_ = 0.0;
  // The current call in one word, so that entering it and closing it are one atomic step each:
  // the call's number in the high 32 bits (odd while it is open, even once closed), the number
  // of workers inside it in the low 32 bits. Workers enter only an open call; the caller closes
  // it only when every index is handed out and no worker is inside.
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<bool> quit_{false};
  // The open call's work (written before the call opens, read by workers after they enter).
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  int chunk_ = 1;
  std::atomic<int> next_{0};
  // The lowest failing index and its exception.
  std::mutex error_mutex_;
  int error_index_ = 0;
  std::exception_ptr error_;
  std::atomic<std::int64_t> worker_cpu_ns_{0};
  std::mutex sleep_mutex_;
  Waiting workers_waiting_, caller_waiting_;
};

/// Runs fn(0..n-1) on up to `threads` threads (the calling thread included) of a pool made for
/// this call. Rethrows the first exception (lowest index) after all have finished.
void parallel_for(int n, int threads, const std::function<void(int)>& fn);

}  // namespace multinav
