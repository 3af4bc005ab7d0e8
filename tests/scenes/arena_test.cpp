#include "scenes/arena.hpp"

#include <gtest/gtest.h>

#include "scenes/params.hpp"

namespace multinav {
namespace {

// A 10 x 8 m arena, a 0.5 m disk: the free band for its centre is [0.5, 9.5] x [0.5, 7.5], and
// [0.55, 9.45] x [0.55, 7.45] with the plans' gap.
const Arena kArena{10.0, 8.0};
constexpr double kR = 0.5;

TEST(Arena, PastWallsIsTheSignedReachBeyondTheNearestWall) {
  // Well inside: minus the free distance to the nearest (west) wall, with and without the gap.
  EXPECT_DOUBLE_EQ(kArena.past_walls_m(Vec2(2.0, 4.0), kR, 0.0), -1.5);
  EXPECT_NEAR(kArena.past_walls_m(Vec2(2.0, 4.0), kR, Arena::kPlanGapM), -1.45, 1e-12);
  // The nearest wall decides: 0.75 m from the north wall's band beats 1.5 m from the west one.
  EXPECT_DOUBLE_EQ(kArena.past_walls_m(Vec2(2.0, 6.75), kR, 0.0), -0.75);
  // Touching the east wall exactly: 0 without the gap, the gap's width past it with it.
  EXPECT_DOUBLE_EQ(kArena.past_walls_m(Vec2(9.5, 4.0), kR, 0.0), 0.0);
  EXPECT_NEAR(kArena.past_walls_m(Vec2(9.5, 4.0), kR, Arena::kPlanGapM), Arena::kPlanGapM, 1e-12);
  // Inside the disk's band but within the gap of the south wall.
  EXPECT_NEAR(kArena.past_walls_m(Vec2(5.0, 0.52), kR, 0.0), -0.02, 1e-12);
  EXPECT_NEAR(kArena.past_walls_m(Vec2(5.0, 0.52), kR, Arena::kPlanGapM), 0.03, 1e-12);
  // Beyond a wall: the centre past the west wall itself.
  EXPECT_DOUBLE_EQ(kArena.past_walls_m(Vec2(-0.25, 4.0), kR, 0.0), 0.75);
}

TEST(Arena, OutsideIsZeroInsideAndThePenetrationBeyond) {
  EXPECT_EQ(kArena.outside_m(Vec2(2.0, 4.0), kR, 0.0), 0.0);
  EXPECT_EQ(kArena.outside_m(Vec2(2.0, 4.0), kR, Arena::kPlanGapM), 0.0);
  EXPECT_EQ(kArena.outside_m(Vec2(5.0, 0.52), kR, 0.0), 0.0);
  EXPECT_NEAR(kArena.outside_m(Vec2(5.0, 0.52), kR, Arena::kPlanGapM), 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(kArena.outside_m(Vec2(10.25, 8.5), kR, 0.0), 1.0);  // the north wall decides
}

TEST(Arena, WallDistanceAndNearestPoint) {
  EXPECT_DOUBLE_EQ(kArena.wall_distance_m(Vec2(2.0, 7.0)), 1.0);
  EXPECT_DOUBLE_EQ(kArena.wall_distance_m(Vec2(11.0, 4.0)), -1.0);
  EXPECT_EQ(kArena.nearest_inside(Vec2(11.0, -2.0)), Vec2(10.0, 0.0));
  EXPECT_EQ(kArena.nearest_inside(Vec2(3.0, 4.0)), Vec2(3.0, 4.0));
  EXPECT_TRUE(kArena.known());
  EXPECT_FALSE((Arena{0.0, 8.0}.known()));
}

TEST(Params, CheckStepsCoverTheDurationWithAtLeastOneStep) {
  Params p;
  p.check_step_s = 0.25;
  EXPECT_EQ(p.check_steps(1.0), 4);
  EXPECT_EQ(p.check_steps(1.1), 5);
  EXPECT_EQ(p.check_steps(0.0), 1);
  // A quotient just above a whole number: one more step without the slack, none with it.
  EXPECT_EQ(p.check_steps(1.0 + 1e-12), 5);
  EXPECT_EQ(p.check_steps(1.0 + 1e-12, 1e-9), 4);
}

}  // namespace
}  // namespace multinav
