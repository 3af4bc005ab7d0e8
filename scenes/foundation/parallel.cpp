#include "scenes/foundation/parallel.hpp"

#include <algorithm>

#include "scenes/foundation/cpu_time.hpp"

namespace multinav {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) {
  const int total = resolve_threads(threads);
  workers_.reserve(static_cast<std::size_t>(total - 1));
  for (int w = 1; w < total; ++w) workers_.emplace_back([this] { work_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::run_indices() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::function<void(int)>& fn = *fn_;
  const int n = n_;
  // Indices in small chunks: one lock per chunk, and the load still balances.
  const int chunk = std::max(1, n / (8 * threads()));
  while (next_ < n) {
    const int begin = next_;
    const int end = std::min(n, begin + chunk);
    next_ = end;
    lock.unlock();
    for (int i = begin; i < end; ++i) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> error_lock(mutex_);
        if (!error_ || i < error_index_) {
          error_index_ = i;
          error_ = std::current_exception();
        }
      }
    }
    lock.lock();
  }
}

void ThreadPool::work_loop() {
  long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
    if (quit_) return;
    seen = generation_;
    if (fn_ == nullptr) continue;  // woke after that call had already finished
    ++busy_;
    lock.unlock();
    const double cpu0 = thread_cpu_seconds();
    run_indices();
    const double spent = thread_cpu_seconds() - cpu0;
    lock.lock();
    worker_cpu_ += spent;
    if (--busy_ == 0) done_.notify_all();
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    n_ = n;
    next_ = 0;
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  run_indices();
  std::unique_lock<std::mutex> lock(mutex_);
  // A worker that woke late finds no index left and leaves at once; wait for those inside.
  done_.wait(lock, [&] { return busy_ == 0 && next_ >= n_; });
  fn_ = nullptr;
  std::exception_ptr error = error_;
  error_ = nullptr;
  lock.unlock();
  if (error) std::rethrow_exception(error);
}

double ThreadPool::worker_cpu_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return worker_cpu_;
}

void parallel_for(int n, int threads, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  ThreadPool pool(std::min(n, std::max(1, threads)));
  pool.parallel_for(n, fn);
}

}  // namespace multinav
