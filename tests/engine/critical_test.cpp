// Closest approach, the spatial grid and the critical-robot test against brute force (SPEC 3).
#include "engine/critical.hpp"
#include "../fleet_defaults.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "scenes/foundation/parallel.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

TEST(ClosestApproach, HeadOnAndPassingAndReceding) {
  // 10 m apart closing at 1 m/s: they meet at t = 10 within a long look-ahead.
  const ClosestApproach meet = closest_approach(Vec2(10, 0), Vec2(-1, 0), 20.0);
  EXPECT_NEAR(meet.t_star, 10.0, 1e-12);
  EXPECT_NEAR(meet.distance, 0.0, 1e-12);
  // The look-ahead clamps t*.
  EXPECT_NEAR(closest_approach(Vec2(10, 0), Vec2(-1, 0), 4.0).distance, 6.0, 1e-12);
  // Passing 2 m to the side.
  EXPECT_NEAR(closest_approach(Vec2(10, 2), Vec2(-1, 0), 20.0).distance, 2.0, 1e-12);
  // Moving apart: closest now.
  EXPECT_NEAR(closest_approach(Vec2(3, 4), Vec2(1, 0), 20.0).t_star, 0.0, 1e-12);
}

std::vector<RobotView> random_layout(Rng& rng, int n, double side) {
  std::vector<RobotView> robots(n);
  for (int i = 0; i < n; ++i) {
    robots[i].id = i + 1;
    robots[i].state.p = Vec2(rng.uniform(0, side), rng.uniform(0, side));
    robots[i].state.heading = rng.uniform(-kPi, kPi);
    robots[i].state.v = rng.uniform(0, 0.3);
    robots[i].goal = Vec2(rng.uniform(0, side), rng.uniform(0, side));
    const double r = rng.uniform01();
    robots[i].phase = r < 0.1   ? RobotPhase::parked
                      : r < 0.2 ? RobotPhase::approach
                                : RobotPhase::moving;
  }
  return robots;
}

TEST(SpatialGrid, RadiusQueriesAndClosePairsMatchBruteForce) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(300));
    std::vector<Vec2> pts(n);
    for (Vec2& p : pts) p = Vec2(rng.uniform(-50, 50), rng.uniform(0, 30));
    const double cell = rng.uniform(0.5, 8.0);
    SpatialGrid grid;
    grid.build(pts, cell);
    const Vec2 q(rng.uniform(-50, 50), rng.uniform(0, 30));
    const double radius = rng.uniform(0.1, 12.0);
    std::set<int> got, want;
    grid.for_each_within(q, radius, [&](int i) { EXPECT_TRUE(got.insert(i).second); });
    for (int i = 0; i < n; ++i) {
      if ((pts[i] - q).norm() <= radius) want.insert(i);
    }
    EXPECT_EQ(got, want);

    std::set<std::pair<int, int>> pairs, pairs_want;
    grid.for_each_close_pair([&](int i, int j, double) {
      EXPECT_TRUE(pairs.insert({i, j}).second);
    });
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if ((pts[i] - pts[j]).norm() < grid.cell_size()) pairs_want.insert({i, j});
      }
    }
    EXPECT_EQ(pairs, pairs_want);
  }
}

TEST(Critical, NeighbourListsAreEveryOtherRobotInRangeInIndexOrderWithOrWithoutAPool) {
  Rng rng(12);
  const Params params;
  const double radius = neighbor_radius(params);
  ThreadPool pool(2);
  for (int trial = 0; trial < 5; ++trial) {
    const Snapshot robots = random_layout(rng, 300, 60.0);
    SpatialGrid grid_alone, grid_pooled;
    NeighborLists alone, pooled;
    find_neighbors(robots, params, grid_alone, alone);
    // Filled twice: the second call reuses the lists of the first.
    find_neighbors(random_layout(rng, 50, 60.0), params, grid_pooled, pooled, &pool);
    find_neighbors(robots, params, grid_pooled, pooled, &pool);
    ASSERT_EQ(pooled.offsets, alone.offsets);
    ASSERT_EQ(pooled.indices, alone.indices);
    std::size_t total = 0;
    for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
      std::vector<int> want;
      for (int j = 0; j < static_cast<int>(robots.size()); ++j) {
        if (j != i && (robots[j].state.p - robots[i].state.p).squaredNorm() <= radius * radius) {
          want.push_back(j);
        }
      }
      const std::span<const int> got = alone.of(i);
      ASSERT_EQ(std::vector<int>(got.begin(), got.end()), want)
          << "trial " << trial << " robot " << i;
      total += want.size();
    }
    EXPECT_GT(total, robots.size());  // the layouts are dense enough to have neighbours
  }
}

TEST(Critical, MostCriticalMatchesBruteForceOnRandomLayouts) {
  Rng rng(11);
  const Params params;
  int with_critical = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Snapshot robots = random_layout(rng, 40, 30.0);
    SpatialGrid grid;
    NeighborLists neighbors;
    find_neighbors(robots, params, grid, neighbors);
    for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
      const CriticalInfo got = most_critical(robots, i, neighbors.of(i), params);
      // Brute force over every other robot.
      int want = -1;
      double best = 0.0;
      for (int j = 0; j < static_cast<int>(robots.size()); ++j) {
        if (j == i || !is_critical(robots[i], robots[j], params, nullptr)) continue;
        const double d = (robots[j].state.p - robots[i].state.p).norm();
        if (want < 0 || d < best) {
          want = j;
          best = d;
        }
      }
      ASSERT_EQ(got.critical, want) << "trial " << trial << " robot " << i;
      if (want >= 0) {
        ++with_critical;
        EXPECT_NEAR(got.distance_m, best, 1e-12);
      }
    }
  }
  EXPECT_GT(with_critical, 100);  // the layouts really exercise the test
}

TEST(Critical, OnlyRobotsAheadWithinDminAreCritical) {
  const Params params;
  RobotView self;
  self.state = {Vec2(5, 5), 0.0, 0.3};
  self.goal = Vec2(15, 5);
  RobotView ahead = self;
  ahead.state = {Vec2(8, 5), kPi, 0.3};
  ahead.goal = Vec2(0, 5);
  RobotView behind = ahead;
  behind.state.p = Vec2(2, 5);
  behind.state.heading = 0.0;
  EXPECT_TRUE(is_critical(self, ahead, params, nullptr));
  EXPECT_FALSE(is_critical(self, behind, params, nullptr));
  // Far to the side, parallel: closest approach stays 6 m > d_min.
  RobotView side = self;
  side.state.p = Vec2(8, 11);
  EXPECT_FALSE(is_critical(self, side, params, nullptr));
  // The angle input is signed from the goal line: an obstacle to the left is positive.
  Snapshot robots{self, ahead};
  robots[1].state.p = Vec2(8, 6);
  const std::vector<int> others{1};
  const CriticalInfo info = most_critical(robots, 0, others, params);
  ASSERT_EQ(info.critical, 1);
  EXPECT_GT(info.angle_rad, 0.0);
  EXPECT_NEAR(info.angle_rad, std::atan2(1.0, 3.0), 1e-12);
}

}  // namespace
}  // namespace multinav
