// The Box2D executor's hand-over of path samples between two threads.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "scenes/foundation/geometry.hpp"

namespace multinav {

/// Called at each path sample time t (absolute [s]) of an executed interval, with every robot's
/// position then. Calls come in time order, from one thread at a time, and not always from the
/// thread that called execute() (see make_box2d_executor).
using SampleCallback = std::function<void(double t, std::span<const Vec2> positions)>;

/// The positions at an interval's sample times, copied on the thread that steps Box2D and given
/// to the sample callback, in order, on another, so that stepping never waits for the callback.
/// The callback appends to every robot's path: at 1000 robots that was 5 % of the stepping
/// thread's time, most of it the page faults of the growing paths (docs/performance.md).
///
/// Room for an interval's samples is made before it starts, so the stepping thread never moves
/// a sample the other is reading.
class SampleHandOver {
 public:
  SampleHandOver() = default;
  SampleHandOver(const SampleHandOver&) = delete;
  SampleHandOver& operator=(const SampleHandOver&) = delete;

  /// Before each interval, with no thread inside: room for up to `samples` samples of `robots`
  /// positions each.
  void start(std::size_t robots, int samples);
  /// The stepping thread: the sample at time t. Throws std::logic_error beyond the room made by
  /// start() (a wrong bound; nothing is overwritten).
  void put(double t, std::span<const Vec2> positions);
  /// The stepping thread: no more samples in this interval (also when it gives up early).
  void close();
  /// The other thread: calls cb for every sample in order as it comes, until close() and the
  /// last one. An exception from cb sets failed() and is rethrown; the later samples are dropped.
  void give(const SampleCallback& cb);
  /// Whether the callback threw in this interval (the stepping thread may stop then).
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  /// Samples there is room for in the current interval.
  int capacity() const { return capacity_; }

 private:
  // The number of samples put, with kClosed set once the stepping thread is done: the one word
  // the other thread waits on.
  static constexpr int kClosed = 1 << 30;

  std::size_t robots_ = 0;
  int capacity_ = 0;
  std::vector<Vec2> positions_;
  std::vector<double> times_;
  std::atomic<int> state_{0};
  std::atomic<bool> failed_{false};
};

}  // namespace multinav
