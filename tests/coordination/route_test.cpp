// Routes around parked robots (coordination/route.hpp): when the search runs, what it returns,
// and that a robot in front of a gate of parked robots too narrow to pass goes around it.
#include <gtest/gtest.h>

#include <cmath>

#include "../fleet_defaults.hpp"
#include "coordination/route.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

const Arena kArena{19.95, 19.95};

// Two obstacles 2.1 m apart across the line x = 10.05 from y = 4 to y = 16: too narrow for a
// clearance of 1.4 on both sides (2.8 m).
std::vector<RouteObstacle> gate(double clearance = 1.4) {
  return {{Vec2(9.0, 10.0), clearance}, {Vec2(11.1, 10.0), clearance}};
}

double route_length(const Vec2& from, const Route& route) {
  return (route.waypoint - from).norm() + route.rest_m;
}

TEST(Route, NoneWhenTheStraightLineIsClear) {
  RouteBuffers buffers;
  const Params params = preset_params(Preset::safe);
  const std::vector<RouteObstacle> aside = {{Vec2(14.0, 10.0), 1.4}};
  EXPECT_FALSE(find_route(Vec2(10.05, 4), Vec2(10.05, 16), aside, params, kArena, buffers));
  EXPECT_TRUE(segment_clear(Vec2(10.05, 4), Vec2(10.05, 16), aside));
  EXPECT_FALSE(segment_clear(Vec2(10.05, 4), Vec2(10.05, 16), gate()));
}

TEST(Route, GoesAroundAGateAndKeepsTheClearance) {
  RouteBuffers buffers;
  const Params params = preset_params(Preset::safe);
  const Vec2 from(10.05, 4), goal(10.05, 16);
  const std::vector<RouteObstacle> obstacles = gate();
  const std::optional<Route> route = find_route(from, goal, obstacles, params, kArena, buffers);
  ASSERT_TRUE(route);
  // In straight sight of the start, clear of both obstacles, and off to one side of the gate.
  EXPECT_TRUE(segment_clear(from, route->waypoint, obstacles));
  EXPECT_GT(std::abs(route->waypoint.x() - 10.05), 1.0);
  // Around one obstacle: longer than the straight line, shorter than a wide detour. Going round
  // the disk of radius 1.4 centred 1.05 m off the line costs about 1.5 m over the 12 m.
  const double length = route_length(from, *route);
  EXPECT_GT(length, 12.0 + 0.5);
  EXPECT_LT(length, 12.0 + 3.0);
}

TEST(Route, KeepsOffTheWallsAndTakesTheOpenSide) {
  // An obstacle 1.2 m from the left wall: the 0.55 m a robot needs there does not fit beside it.
  RouteBuffers buffers;
  const Params params = preset_params(Preset::safe);
  const Vec2 from(1.2, 4), goal(1.2, 16);
  const std::vector<RouteObstacle> obstacles = {{Vec2(1.2, 10), 1.4}};
  const std::optional<Route> route = find_route(from, goal, obstacles, params, kArena, buffers);
  ASSERT_TRUE(route);
  EXPECT_GT(route->waypoint.x(), 1.2 + 1.0);
}

TEST(Route, NoneWhenTheGoalIsWalledInOrTooFar) {
  RouteBuffers buffers;
  const Params params = preset_params(Preset::safe);
  std::vector<RouteObstacle> ring;
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * kPi * k / 12.0;
    ring.push_back({Vec2(10, 10) + 2.5 * unit_vector(a), 1.4});
  }
  EXPECT_FALSE(find_route(Vec2(10, 3), Vec2(10, 10), ring, params, kArena, buffers));
  // Beyond kRouteRangeM no search is made, blocked or not.
  const Arena big{100, 100};
  const std::vector<RouteObstacle> in_the_way = {{Vec2(50, 50), 1.4}};
  EXPECT_FALSE(find_route(Vec2(50, 50 - kRouteRangeM), Vec2(50, 50 + kRouteRangeM), in_the_way,
                          params, big, buffers));
}

Snapshot gate_snapshot() {
  Snapshot robots(3);
  robots[0].id = 1;
  robots[0].state = {Vec2(9.0, 10.0), 0.0, 0.0};
  robots[0].goal = robots[0].state.p;
  robots[0].phase = RobotPhase::parked;
  robots[1].id = 2;
  robots[1].state = {Vec2(11.1, 10.0), 0.0, 0.0};
  robots[1].goal = robots[1].state.p;
  robots[1].phase = RobotPhase::parked;
  robots[2].id = 3;
  robots[2].state = {Vec2(10.05, 4.0), kPi / 2, 0.0};
  robots[2].goal = Vec2(10.05, 16.0);
  return robots;
}

TEST(RoutePlanner, SetsTheWaypointOfABlockedRobotOnly) {
  RoutePlanner routes;
  Snapshot robots = gate_snapshot();
  const Params safe = preset_params(Preset::safe);
  routes.update(robots, safe, kArena);
  EXPECT_FALSE(robots[0].has_waypoint);
  EXPECT_FALSE(robots[1].has_waypoint);
  ASSERT_TRUE(robots[2].has_waypoint);
  EXPECT_GT(robots[2].route_rest_m, 0.0);
  // The goal line now points past the gate, not through it.
  const double through = kPi / 2;
  EXPECT_GT(std::abs(wrap_angle(robots[2].goal_heading() - through)), 0.1);
  EXPECT_NEAR(robots[2].goal_distance(), 12.0, 1e-12);

  // paper: no routes; and a robot that moved past the gate has none any more.
  Snapshot paper_robots = gate_snapshot();
  routes.update(paper_robots, preset_params(Preset::paper), kArena);
  EXPECT_FALSE(paper_robots[2].has_waypoint);
  robots[2].state.p = Vec2(10.05, 13.0);
  routes.update(robots, safe, kArena);
  EXPECT_FALSE(robots[2].has_waypoint);
  EXPECT_EQ(robots[2].route_rest_m, 0.0);
}

TEST(RoutePlanner, AGoalNextToAParkedRobotStaysReachable) {
  // Goals may lie 2 r apart: from a parked robot next to its goal the route keeps no more than
  // the goal's distance (here 1.08 m, under the 1.4 m clearance), else the goal is walled in.
  RoutePlanner routes;
  Snapshot robots = gate_snapshot();
  robots[2].goal = Vec2(9.6, 10.9);
  ASSERT_LT((robots[2].goal - robots[0].state.p).norm(), 1.1);
  routes.update(robots, preset_params(Preset::safe), kArena);
  ASSERT_TRUE(robots[2].has_waypoint);
  const double straight = robots[2].goal_distance();
  EXPECT_LT(robots[2].route_rest_m + (robots[2].waypoint - robots[2].state.p).norm(),
            1.4 * straight);  // round parked robot 1, not the gate
}

TEST(Route, NoneWhileTheBlockIsFartherThanTheSearchDistance) {
  // The gate lies 13 m ahead: beyond kRouteBlockedWithinM the robot heads straight on for now.
  RouteBuffers buffers;
  const Params params = preset_params(Preset::safe);
  const Vec2 from(10.05, 1.0), goal(10.05, 19.0);
  std::vector<RouteObstacle> far_gate = {{Vec2(9.0, 14.0), 1.4}, {Vec2(11.1, 14.0), 1.4}};
  EXPECT_FALSE(segment_clear(from, goal, far_gate));
  EXPECT_FALSE(find_route(from, goal, far_gate, params, kArena, buffers));
  // The same gate 6 m ahead is searched around.
  for (RouteObstacle& o : far_gate) o.centre.y() = 7.0;
  EXPECT_TRUE(find_route(from, goal, far_gate, params, kArena, buffers));
}

// End to end: a robot whose straight line runs through a gate of two parked robots 2.1 m apart.
// Without routes scored coordination waits in front of the gate until the time limit (the score,
// the straight-line time to the goal, is lowest there); with them it goes round and arrives.
TEST(RoutePlanner, ARobotInFrontOfAGateOfParkedRobotsGoesRound) {
  Scene scene;
  scene.name = "gate";
  scene.robots = {{1, Vec2(9.0, 10.0), Vec2(9.0, 10.0), 0.0, 0.0, {}},
                  {2, Vec2(11.1, 10.0), Vec2(11.1, 10.0), 0.0, 0.0, {}},
                  {3, Vec2(10.05, 4.0), Vec2(10.05, 16.0), 90.0, 0.0, {}}};
  Params params = resolve_params(scene, Preset::safe, scene.name);
  params.time_limit_s = 200.0;
  const auto planner = make_planner("nn");
  const RunResult routed = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_TRUE(routed.all_reached);
  EXPECT_TRUE(routed.collision_free);
  EXPECT_LT(routed.robots[2].travel_time_s, 1.3 * routed.robots[2].straight_line_time_s);
  EXPECT_GE(routed.min_clearance_m, params.squeeze_clearance_m - 1e-3);

  params.route_clearance_m = 0.0;
  const RunResult straight = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_FALSE(straight.all_reached);
}

}  // namespace
}  // namespace multinav
