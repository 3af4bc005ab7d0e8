#include "engine/sample_hand_over.hpp"

#include <algorithm>
#include <stdexcept>

namespace multinav {

void SampleHandOver::start(std::size_t robots, int samples) {
  if (samples >= kClosed) throw std::logic_error("path sample hand-over: too many samples");
  robots_ = robots;
  capacity_ = std::max(0, samples);
  positions_.resize(static_cast<std::size_t>(capacity_) * robots);
  times_.resize(static_cast<std::size_t>(capacity_));
  state_.store(0);
  failed_.store(false);
}

void SampleHandOver::put(double t, std::span<const Vec2> positions) {
  const int count = state_.load(std::memory_order_relaxed) & ~kClosed;
  if (count >= capacity_ || positions.size() != robots_) {
    throw std::logic_error("path sample hand-over: more samples (or robots) than made room for");
  }
  times_[count] = t;
  std::copy(positions.begin(), positions.end(),
            positions_.begin() + static_cast<std::ptrdiff_t>(count * robots_));
  state_.store(count + 1, std::memory_order_release);
  state_.notify_one();
}

void SampleHandOver::close() {
  state_.fetch_or(kClosed, std::memory_order_release);
  state_.notify_one();
}

void SampleHandOver::give(const SampleCallback& cb) {
  int given = 0;
  for (;;) {
    const int state = state_.load(std::memory_order_acquire);
    const int count = state & ~kClosed;
    for (; given < count; ++given) {
      try {
        cb(times_[given], {positions_.data() + static_cast<std::size_t>(given) * robots_, robots_});
      } catch (...) {
        failed_.store(true, std::memory_order_release);
        throw;
      }
    }
    if (state & kClosed) return;
    state_.wait(state, std::memory_order_acquire);
  }
}

}  // namespace multinav
