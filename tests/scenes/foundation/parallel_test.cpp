// The project's parallel-for: every index exactly once, on a pool that is reused across calls,
// the lowest index's exception rethrown after all indices ran, and serial pools alike.
#include "scenes/foundation/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace multinav {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceAcrossManyCalls) {
  // 16: more threads than most test machines have cores (such a pool never polls).
  for (int threads : {1, 2, 3, 16}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int n : {0, 1, 2, 7, 1000}) {
      for (int repeat = 0; repeat < 20; ++repeat) {
        std::vector<int> hit(n, 0);
        pool.parallel_for(n, [&](int i) { hit[i] += 1; });
        for (int h : hit) ASSERT_EQ(h, 1) << threads << " threads, n = " << n;
      }
    }
  }
}

TEST(ThreadPool, NoMoreIndicesThanThreadsRunAtTheSameTime) {
  // Each index waits (up to 10 s) until every other has started: only indices on threads of
  // their own can all get past that. Every other call comes after the workers went to sleep
  // (they poll for kSpinSeconds only), so both ways of waking them are used (a pool with more
  // threads than the hardware never polls: it is woken from sleep only).
  for (int threads : {2, 3}) {
    ThreadPool pool(threads);
    for (int repeat = 0; repeat < 20; ++repeat) {
      if (repeat % 2 == 1) {
        std::this_thread::sleep_for(
            std::chrono::duration<double>(10.0 * ThreadPool::kSpinSeconds + 1e-3));
      }
      std::atomic<int> started{0};
      std::atomic<int> saw_all{0};
      pool.parallel_for(threads, [&](int) {
        started.fetch_add(1);
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (started.load() < threads && std::chrono::steady_clock::now() < until) {
          std::this_thread::yield();
        }
        if (started.load() == threads) saw_all.fetch_add(1);
      });
      ASSERT_EQ(saw_all.load(), threads) << threads << " threads";
    }
  }
}

TEST(ThreadPool, RethrowsTheLowestIndexAfterAllRan) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    std::vector<int> hit(100, 0);
    try {
      pool.parallel_for(100, [&](int i) {
        hit[i] = 1;
        if (i == 30 || i == 70) throw std::runtime_error(std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "30");
    }
    for (int h : hit) EXPECT_EQ(h, 1);
    // The pool still works after an exception.
    std::vector<int> again(100, 0);
    pool.parallel_for(100, [&](int i) { again[i] = 1; });
    for (int h : again) EXPECT_EQ(h, 1);
  }
}

TEST(ThreadPool, ResolvesZeroToAllCores) {
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(3), 3);
}

}  // namespace
}  // namespace multinav
