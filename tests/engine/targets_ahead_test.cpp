// The hand-over of plan targets between the Box2D executor's two threads.
#include "engine/targets_ahead.hpp"
#include "../fleet_defaults.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace multinav {
namespace {

std::vector<Trajectory> three_plans() {
  const Params params;
  return {make_segment({Vec2(2, 2), 0.0, 0.1}, 0.5, 0.05, 2.0, params),
          make_segment({Vec2(8, 3), 1.0, 0.3}, -0.5, -0.05, 2.0, params),
          make_segment({Vec2(5, 9), -2.0, 0.0}, -2.0, 0.0, 2.0, params)};
}

TEST(TargetsAhead, ASmallRingWrapsAndHandsOverEveryRowInOrder) {
  const std::vector<Trajectory> plans = three_plans();
  const int steps = 120;
  const double h = 2.0 / steps;
  TargetsAhead ring(1);  // one byte: the fewest rows
  ring.start(plans.size(), steps);
  ASSERT_EQ(ring.rows(), TargetsAhead::kMinRows);
  std::thread computing([&] { ring.compute(plans, steps, h); });
  int wrong = 0;
  for (int k = 0; k < steps; ++k) {
    const std::span<const Vec2> row = ring.row(k);
    for (std::size_t i = 0; i < plans.size() && i < row.size(); ++i) {
      if (row[i] != plans[i].state_at((k + 1) * h).p) ++wrong;
    }
    if (row.size() != plans.size()) ++wrong;
    ring.release(k);
  }
  computing.join();
  EXPECT_EQ(wrong, 0);
}

TEST(TargetsAhead, AWholeIntervalFitsWithTheDefaultLimit) {
  TargetsAhead ring;
  ring.start(10000, 120);
  EXPECT_EQ(ring.rows(), 120);
  // Beyond the limit the ring shrinks to what fits: 32 MiB / (16 B x 100,000 robots) = 20 rows.
  ring.start(100000, 120);
  EXPECT_EQ(ring.rows(), 20);
}

TEST(TargetsAhead, StopReleasesAComputingThreadThatWaitsForRoom) {
  const std::vector<Trajectory> plans = three_plans();
  TargetsAhead ring(1);
  ring.start(plans.size(), 100);
  std::thread computing([&] { ring.compute(plans, 100, 0.02); });
  // Take two rows, then give up: the computing thread fills the ring and waits for room, and
  // only stop() can end that wait.
  for (int k = 0; k < 2; ++k) {
    ring.row(k);
    ring.release(k);
  }
  // Long enough for it to fill the ring and go to sleep, so that only stop()'s wake-up (not its
  // flag, read before sleeping) can end the wait.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ring.stop();
  computing.join();  // never returns if stop() did not wake it
  SUCCEED();
}

}  // namespace
}  // namespace multinav
