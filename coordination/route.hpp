// Routes around parked robots [ours: not in the paper or SPEC]. A parked robot never moves again,
// so it is a fixed obstacle, and a robot whose straight line to its goal passes one closer than
// route_clearance_m heads for the next waypoint of the shortest route that keeps that distance
// instead of for its goal. Without it, scored coordination, which scores a motion by the
// straight-line time to the goal, parks a robot for good in front of a gate of parked robots too
// narrow to pass: any detour looks worse than waiting there.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "engine/robot_state.hpp"
#include "engine/spatial_grid.hpp"
#include "scenes/arena.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// Side of a route search cell [m]: a gap between two obstacles passes the search when it leaves
/// about one cell on top of the clearance on each side.
inline constexpr double kRouteCellM = 0.2;
/// Routes are searched only when the straight line is blocked within this distance of the robot
/// [m] (about three look-ahead plans at v_max, 7.2 m, rounded up): an obstacle farther along is
/// left until the robot comes closer, and the search is the largest planning cost of a run.
inline constexpr double kRouteBlockedWithinM = 8.0;
/// Routes are searched for goals at most this far away [m]; a robot farther from its goal heads
/// straight for it until it comes within range (the search window, the straight line's bounding
/// box grown by twice the clearance plus a cell on each side, then spans at most about 36 m on a
/// side and, for the safe clearance, some 20,000 cells).
inline constexpr double kRouteRangeM = 30.0;

/// A parked robot as an obstacle of the route search: centre and the distance to keep [m].
struct RouteObstacle {
  Vec2 centre = Vec2::Zero();
  double clearance_m = 0.0;
};

/// What the search found: the farthest point of the route in straight sight of the start, and the
/// route's length from there to the goal.
struct Route {
  Vec2 waypoint = Vec2::Zero();
  double rest_m = 0.0;
};

/// Whether the segment a-b keeps every obstacle's clearance.
bool segment_clear(const Vec2& a, const Vec2& b, std::span<const RouteObstacle> obstacles);

/// The search's reusable buffers (one search at a time).
struct RouteBuffers {
  std::vector<char> blocked;
  std::vector<double> cost;
  std::vector<int> parent;
  std::vector<std::pair<double, int>> heap;
  std::vector<Vec2> cells;
};

/// The shortest route from `from` to `goal` on a kRouteCellM grid that keeps every obstacle's
/// clearance and the robot's disk (`model`'s radius_m plus Arena::kPlanGapM) inside the arena,
/// searched in the
/// straight line's bounding box grown by twice the largest clearance plus a cell, within the
/// arena. nullopt when the straight
/// line is clear within kRouteBlockedWithinM, the goal is beyond kRouteRangeM, or no route exists
/// in the window.
std::optional<Route> find_route(const Vec2& from, const Vec2& goal,
                                std::span<const RouteObstacle> obstacles, const RobotModel& model,
                                const Arena& arena, RouteBuffers& buffers);

/// Sets the waypoint and route_rest_m of every moving robot in `robots` whose straight line to its
/// goal passes a parked robot closer than the pair's route clearance (a margin over r_i + r_j:
/// route_clearance_m for two robots of the fleet's default size, scenes/robot_model.hpp), from
/// that snapshot's parked robots; clears them for every other robot. From a parked robot the
/// clearance is never more than it is from the robot now or from the robot's goal (as in scored
/// coordination's clearances). Does nothing when route_clearance_m is 0 (paper). The result depends
/// on the snapshot only.
class RoutePlanner {
 public:
  void update(Snapshot& robots, const Params& params, const Arena& arena);

 private:
  std::vector<Vec2> parked_points_;
  std::vector<double> parked_radii_;
  SpatialGrid parked_grid_;
  std::vector<RouteObstacle> obstacles_;
  RouteBuffers buffers_;
};

}  // namespace multinav
