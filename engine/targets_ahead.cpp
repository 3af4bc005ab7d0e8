#include "engine/targets_ahead.hpp"

#include <algorithm>

namespace multinav {

void TargetsAhead::start(std::size_t robots, int steps) {
  robots_ = robots;
  const std::size_t fit = max_bytes_ / (sizeof(Vec2) * std::max<std::size_t>(1, robots));
  const std::size_t wanted = static_cast<std::size_t>(std::max(1, steps));
  rows_ = static_cast<int>(std::min(wanted, std::max<std::size_t>(kMinRows, fit)));
  targets_.resize(static_cast<std::size_t>(rows_) * robots);
  computed_.store(0);
  taken_.store(0);
  stopped_.store(false);
}

void TargetsAhead::compute(std::span<const Trajectory> plans, int steps, double step_s) noexcept {
  for (int k = 0; k < steps; ++k) {
    // Row k reuses the slot of row k - rows_, which must have been released.
    for (int taken = taken_.load(std::memory_order_acquire); taken <= k - rows_;
         taken = taken_.load(std::memory_order_acquire)) {
      if (stopped_.load(std::memory_order_acquire)) return;
      taken_.wait(taken, std::memory_order_acquire);
    }
    if (stopped_.load(std::memory_order_acquire)) return;
    fill_row(plans, k, step_s,
             {targets_.data() + static_cast<std::size_t>(k % rows_) * robots_, robots_});
    computed_.store(k + 1, std::memory_order_release);
    computed_.notify_one();
  }
}

std::span<const Vec2> TargetsAhead::row(int k) {
  for (int computed = computed_.load(std::memory_order_acquire); computed <= k;
       computed = computed_.load(std::memory_order_acquire)) {
    computed_.wait(computed, std::memory_order_acquire);
  }
  return {targets_.data() + static_cast<std::size_t>(k % rows_) * robots_, robots_};
}

void TargetsAhead::fill_row(std::span<const Trajectory> plans, int k, double step_s,
                            std::span<Vec2> out) noexcept {
  const double t_next_local = (k + 1) * step_s;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = plans[i].state_at(t_next_local).p;
}

void TargetsAhead::release(int k) {
  taken_.store(k + 1, std::memory_order_release);
  taken_.notify_one();
}

void TargetsAhead::stop() {
  stopped_.store(true, std::memory_order_release);
  // A change of taken_ wakes a computing thread that waits on it (a wait started after this
  // returns at once, since the value it waits to change has already changed).
  taken_.fetch_add(1, std::memory_order_acq_rel);
  taken_.notify_one();
}

}  // namespace multinav
