#include "scenes/foundation/parallel.hpp"

#include <algorithm>
#include <chrono>

#include "scenes/foundation/cpu_time.hpp"

namespace multinav {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

namespace {

constexpr std::uint64_t kOneCall = std::uint64_t{1} << 32;

bool is_open(std::uint64_t ticket) {
  return ((ticket >> 32) & 1u) != 0;
}
std::uint64_t inside(std::uint64_t ticket) {
  return ticket & (kOneCall - 1);
}

// A polling loop's pause: lets the other hardware thread of a core run, costs no system call.
void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  const int total = resolve_threads(threads);
  spin_s_ = total <= resolve_threads(0) ? kSpinSeconds : 0.0;
  workers_.reserve(static_cast<std::size_t>(total - 1));
  for (int w = 1; w < total; ++w) workers_.emplace_back([this] { work_loop(); });
}

ThreadPool::~ThreadPool() {
  quit_.store(true);
  // Wakes every worker, polling or asleep: the call number changes.
  ticket_.fetch_add(2 * kOneCall);
  wake(workers_waiting_);
  for (std::thread& t : workers_) t.join();
}

template <class Done>
std::uint64_t ThreadPool::wait_until(Waiting& waiting, const Done& done) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(spin_s_));
  for (int polls = 1;; ++polls) {
    const std::uint64_t now = ticket_.load();
    if (done(now)) return now;
    if (polls % 64 == 0 && std::chrono::steady_clock::now() >= until) break;
    cpu_relax();
  }
  // Counted before the ticket is read again, and the waker changes the ticket before it reads
  // the count (both sequentially consistent): either this thread sees the new ticket, or the
  // waker sees it counted and wakes it under the mutex.
  std::unique_lock<std::mutex> lock(sleep_mutex_);
  waiting.sleepers.fetch_add(1);
  std::uint64_t now = 0;
  waiting.cv.wait(lock, [&] { return done(now = ticket_.load()); });
  waiting.sleepers.fetch_sub(1);
  return now;
}

void ThreadPool::wake(Waiting& waiting) {
  if (waiting.sleepers.load() == 0) return;
  { std::lock_guard<std::mutex> lock(sleep_mutex_); }
  waiting.cv.notify_all();
}

void ThreadPool::run_indices() {
  const std::function<void(int)>& fn = *fn_;
  const int n = n_;
  for (;;) {
    const int begin = next_.fetch_add(chunk_, std::memory_order_relaxed);
    if (begin >= n) return;
    const int end = std::min(n, begin + chunk_);
    for (int i = begin; i < end; ++i) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex_);
        if (!error_ || i < error_index_) {
          error_index_ = i;
          error_ = std::current_exception();
        }
      }
    }
  }
}

void ThreadPool::work_loop() {
  // The call number as the pool was made (not as this thread finds it: a call may be open
  // already). Workers wait for it to change only: the count of workers inside changes as
  // others come and go, and waking on that woke every sleeping worker at every departure.
  std::uint64_t seen_call = 0;
  for (;;) {
    // After `seen_call` was read: a pool destroyed before this thread first ran has changed the
    // ticket already, and set quit_ before that.
    if (quit_.load()) return;
    std::uint64_t ticket =
        wait_until(workers_waiting_, [&](std::uint64_t t) { return (t >> 32) != seen_call; });
    if (quit_.load()) return;
    seen_call = ticket >> 32;
    // Enter the call if it is still open; one that closed meanwhile only sends this worker round
    // again (to find the call number changed at once).
    while (is_open(ticket) && (ticket >> 32) == seen_call &&
           !ticket_.compare_exchange_weak(ticket, ticket + 1)) {
    }
    if (!is_open(ticket) || (ticket >> 32) != seen_call) continue;
    const double cpu0 = thread_cpu_seconds();
    run_indices();
    worker_cpu_ns_.fetch_add(static_cast<std::int64_t>((thread_cpu_seconds() - cpu0) * 1e9),
                             std::memory_order_relaxed);
    // The last worker out wakes the caller, which waits for nobody to be inside.
    if (inside(ticket_.fetch_sub(1) - 1) == 0) wake(caller_waiting_);
  }
}

void ThreadPool::parallel_for(int n, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    // Same contract without the pool: every index runs, the lowest index's exception wins.
    std::exception_ptr error;
    for (int i = 0; i < n; ++i) {
      try {
        fn(i);
      } catch (...) {
        if (!error) error = std::current_exception();
      }
    }
    if (error) std::rethrow_exception(error);
    return;
  }
  fn_ = &fn;
  n_ = n;
  // Small chunks balance robots of very different cost (most wait, a few re-plan); with
  // n <= threads() one index each, as promised.
  chunk_ = std::max(1, n / (32 * threads()));
  next_.store(0, std::memory_order_relaxed);
  error_ = nullptr;
  // Open: the call's number becomes odd, nobody is inside yet.
  std::uint64_t ticket = ticket_.load(std::memory_order_relaxed);
  ticket = (((ticket >> 32) + 1) << 32);
  ticket_.store(ticket);
  wake(workers_waiting_);
  run_indices();
  // Close once nobody is inside: a worker that comes later finds the call closed and leaves it.
  const std::uint64_t closed = ticket + kOneCall;
  for (;;) {
    std::uint64_t now = wait_until(caller_waiting_, [](std::uint64_t t) { return inside(t) == 0; });
    if (ticket_.compare_exchange_strong(now, closed)) break;
  }
  fn_ = nullptr;
  std::exception_ptr error = error_;
  error_ = nullptr;
  if (error) std::rethrow_exception(error);
}

double ThreadPool::worker_cpu_seconds() const {
  return 1e-9 * static_cast<double>(worker_cpu_ns_.load(std::memory_order_relaxed));
}

void parallel_for(int n, int threads, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  ThreadPool pool(std::min(n, std::max(1, threads)));
  pool.parallel_for(n, fn);
}

}  // namespace multinav
