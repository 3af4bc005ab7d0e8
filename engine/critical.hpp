// Critical-robot detection (SPEC section 3): closest approach under constant velocities over the
// look-ahead, restricted to robots ahead (within 90 deg of the goal direction), found through the
// spatial grid.
#pragma once

#include <span>
#include <vector>

#include "engine/robot_state.hpp"
#include "engine/spatial_grid.hpp"
#include "scenes/params.hpp"

namespace multinav {

class ThreadPool;

struct ClosestApproach {
  /// Time of closest approach [s], in [0, horizon].
  double t_star = 0.0;
  /// Distance at that time [m].
  double distance = 0.0;
};

/// Closest approach of two points with relative position r = p_j - p_i and relative velocity
/// w = v_j - v_i over [0, horizon].
ClosestApproach closest_approach(const Vec2& r, const Vec2& w, double horizon);

/// The most critical robot of one robot, and the planner's inputs (SPEC 4).
struct CriticalInfo {
  /// Index of the most critical robot, or -1 when none is critical.
  int critical = -1;
  /// |p_critical - p_self| [m].
  double distance_m = 0.0;
  /// Signed angle from the goal line to the line self -> critical [rad], in (-pi, pi].
  double angle_rad = 0.0;
  /// Closest approach to it over the look-ahead.
  ClosestApproach approach;
};

/// Neighbours of every robot in compressed-row form: the others within `radius` of robot i are
/// indices[offsets[i] .. offsets[i+1]).
struct NeighborLists {
  std::vector<int> offsets;
  std::vector<int> indices;
  /// find_neighbors' per-robot lists before they are joined (kept to reuse their memory).
  std::vector<std::vector<int>> lists;
  std::span<const int> of(int i) const {
    return std::span<const int>(indices).subspan(offsets[i], offsets[i + 1] - offsets[i]);
  }
};

/// The largest radius and top speed of a fleet: what bounds the reach of any pair.
struct FleetBounds {
  double radius_m = 0.0;
  double v_max = 0.0;
};
FleetBounds fleet_bounds(const Snapshot& robots);
FleetBounds fleet_bounds(std::span<const RobotModel> models);

/// The distance within which another robot can matter to a decision: it can reach d_min (or the
/// potential field's range, or the parked clearance of the two largest robots) within the
/// look-ahead, both at the fleet's top speed.
double neighbor_radius(const Params& params, const FleetBounds& fleet);

/// Builds `grid` over the snapshot's positions and fills the neighbour lists, searching on
/// `pool` when given (the lists are the same either way).
void find_neighbors(const Snapshot& robots, const Params& params, SpatialGrid& grid,
                    NeighborLists& out, ThreadPool* pool = nullptr);

/// Whether a robot is in its end game: parked, in final approach, or within final-approach range
/// (of its own limits).
bool in_end_game(const RobotView& robot, const Params& params);

/// The centre distance robot `self` keeps from `other` (SPEC 3, 7): d_min between moving robots
/// (a reaction distance, the same for every pair); the pair's parked clearance (a margin over
/// r_i + r_j, scenes/robot_model.hpp) when the other is parked, or when either robot is in its end
/// game. Goals may be as close as that, so two robots arriving at neighbouring goals must not
/// demand d_min of each other, or neither could ever park [ours].
double pair_clearance(const RobotView& self, const RobotView& other, const Params& params);
/// The same, given whether either robot is in its end game.
double pair_clearance(bool either_in_end_game, const RobotView& self, const RobotView& other,
                      const Params& params);

/// Whether robot j is critical for robot i (SPEC 3), and the closest approach.
bool is_critical(const RobotView& self, const RobotView& other, const Params& params,
                 ClosestApproach* approach);

/// The most critical robot of robot i among its neighbours (nearest critical; ties: lower index).
CriticalInfo most_critical(const Snapshot& robots, int i, std::span<const int> neighbors,
                           const Params& params);

}  // namespace multinav
