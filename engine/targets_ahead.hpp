// The Box2D executor's hand-over of plan targets between two threads.
#pragma once

#include <atomic>
#include <cstddef>
#include <span>
#include <vector>

#include "engine/trajectory.hpp"
#include "scenes/foundation/geometry.hpp"

namespace multinav {

/// The sub-steps' plan targets (where each plan puts its robot at the end of each sub-step),
/// computed on one thread and taken in order on another: a ring of rows of one target per robot.
/// Targets depend on the plans only, never on the physics, so computing them ahead changes no
/// result.
///
/// The ring holds a whole interval when that fits in `max_bytes` (with the defaults up to about
/// 17,000 robots), so the computing thread does not wait for the taking one: with a ring of 8
/// rows, a wake-up at every sub-step cost as much as the work it moved (docs/performance.md).
/// Longer intervals or more robots wrap the ring, and the hand-over per sub-step comes back.
class TargetsAhead {
 public:
  static constexpr std::size_t kDefaultMaxBytes = std::size_t{32} << 20;
  /// The fewest rows, whatever `max_bytes` says.
  static constexpr int kMinRows = 8;

  explicit TargetsAhead(std::size_t max_bytes = kDefaultMaxBytes) : max_bytes_(max_bytes) {}
  TargetsAhead(const TargetsAhead&) = delete;
  TargetsAhead& operator=(const TargetsAhead&) = delete;

  /// Before each interval of `steps` sub-steps, with no thread inside.
  void start(std::size_t robots, int steps);
  /// The computing thread: row k holds plans[i].state_at((k + 1) step_s).p, computed at most a
  /// ring ahead of the taking. Returns early once stop() is called. It cannot throw, so the
  /// taking thread never waits for a row that will not come.
  void compute(std::span<const Trajectory> plans, int steps, double step_s) noexcept;
  /// The taking thread: row k, waiting until it is computed. Rows are taken in order, k = 0, 1,
  /// ..., each released before the next is asked for.
  std::span<const Vec2> row(int k);
  /// The taking thread is done with row k.
  void release(int k);
  /// The taking thread is done (or gave up): the computing thread stops waiting for it.
  void stop();
  /// Rows of the ring for the current interval.
  int rows() const { return rows_; }

  /// Sub-step k's targets (the one definition, with or without a second thread):
  /// out[i] = plans[i].state_at((k + 1) step_s).p.
  static void fill_row(std::span<const Trajectory> plans, int k, double step_s,
                       std::span<Vec2> out) noexcept;

 private:
  std::size_t max_bytes_;
  std::size_t robots_ = 0;
  int rows_ = 1;
  std::vector<Vec2> targets_;
  std::atomic<int> computed_{0}, taken_{0};
  std::atomic<bool> stopped_{false};
};

}  // namespace multinav
