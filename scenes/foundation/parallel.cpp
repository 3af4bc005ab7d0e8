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
  // Wakes every worker, polling or asleep: the ticket changes.
  ticket_.fetch_add(2 * kOneCall);
  wake_sleepers();
  for (std::thread& t : workers_) t.join();
}

std::uint64_t ThreadPool::wait_for_change(std::uint64_t seen) {
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(spin_s_));
  for (int polls = 1;; ++polls) {
    const std::uint64_t now = ticket_.load(std::memory_order_acquire);
    if (now != seen) return now;
    if (polls % 64 == 0 && std::chrono::steady_clock::now() >= until) break;
    cpu_relax();
  }
  // Counted before the ticket is read again, and the waker changes the ticket before it reads
  // the count (both sequentially consistent): either this thread sees the new ticket, or the
  // waker sees it counted and wakes it under the mutex.
  std::unique_lock<std::mutex> lock(sleep_mutex_);
  sleepers_.fetch_add(1);
  std::uint64_t now = 0;
  sleep_cv_.wait(lock, [&] { return (now = ticket_.load()) != seen; });
  sleepers_.fetch_sub(1);
  return now;
}

void ThreadPool::wake_sleepers() {
  if (sleepers_.load() == 0) return;
  { std::lock_guard<std::mutex> lock(sleep_mutex_); }
  sleep_cv_.notify_all();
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
  // The ticket as the pool was made (not as this thread finds it: a call may be open already).
  std::uint64_t seen = 0;
  std::uint64_t last_call = ~std::uint64_t{0};
  for (;;) {
    // After `seen` was read: a pool destroyed before this thread first ran has changed the
    // ticket already, and set quit_ before that.
    if (quit_.load()) return;
    std::uint64_t ticket = wait_for_change(seen);
    if (quit_.load()) return;
    // Enter the call if it is open and new to this worker; a call that closed meanwhile, or the
    // counts other workers change, only send it round again.
    while (is_open(ticket) && (ticket >> 32) != last_call &&
           !ticket_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acquire)) {
    }
    seen = ticket;
    if (!is_open(ticket) || (ticket >> 32) == last_call) continue;
    last_call = ticket >> 32;
    seen = ticket + 1;
    const double cpu0 = thread_cpu_seconds();
    run_indices();
    worker_cpu_ns_.fetch_add(static_cast<std::int64_t>((thread_cpu_seconds() - cpu0) * 1e9),
                             std::memory_order_relaxed);
    seen = ticket_.fetch_sub(1) - 1;
    wake_sleepers();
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
  wake_sleepers();
  run_indices();
  // Close once nobody is inside: a worker that comes later finds the call closed and leaves it.
  const std::uint64_t closed = ticket + kOneCall;
  std::uint64_t now = ticket_.load(std::memory_order_acquire);
  for (;;) {
    if (inside(now) == 0) {
      if (ticket_.compare_exchange_weak(now, closed, std::memory_order_acq_rel)) break;
      continue;
    }
    now = wait_for_change(now);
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
