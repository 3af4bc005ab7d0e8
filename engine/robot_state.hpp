// The state of robots as planners and coordination see it: a frozen snapshot per interval.
#pragma once

#include <vector>

#include "scenes/foundation/geometry.hpp"
#include "scenes/robot_model.hpp"

namespace multinav {

/// Kinematic state of one robot.
struct RobotState {
  /// Centre position [m].
  Vec2 p = Vec2::Zero();
  /// Heading [rad], counter-clockwise from +x.
  double heading = 0.0;
  /// Speed along the heading [m/s], >= 0.
  double v = 0.0;

  Vec2 velocity() const { return v * unit_vector(heading); }
};

enum class RobotPhase {
  moving,    ///< planning every interval
  approach,  ///< final approach: braking to stop on the goal
  parked,    ///< arrived: an obstacle for the others
};

/// One robot in the frozen snapshot every planner decides from (RVO2's two-phase rule).
struct RobotView {
  int id = 0;
  RobotState state;
  /// The robot's own body and limits: everything that plans or checks its motion reads them here.
  RobotModel model;
  Vec2 goal = Vec2::Zero();
  RobotPhase phase = RobotPhase::moving;
  /// Whether parked robots block the straight line to the goal, so that the robot heads for
  /// `waypoint`, the next point of the route around them (coordination/route.hpp) [ours].
  bool has_waypoint = false;
  Vec2 waypoint = Vec2::Zero();
  /// Length of that route from the waypoint on to the goal [m]; 0 without a waypoint.
  double route_rest_m = 0.0;
  /// Time since the robot last came closer to its goal [s] (coordination/step_aside.hpp) [ours].
  double stalled_s = 0.0;
  /// Whether `goal` is not the robot's home but a point beside a blocked robot's way that it steps
  /// aside to (coordination/step_aside.hpp) [ours].
  bool stepping_aside = false;

  /// The velocity others assume this robot keeps (zero when parked).
  Vec2 velocity() const { return phase == RobotPhase::parked ? Vec2::Zero() : state.velocity(); }
  /// Where the robot heads: its waypoint when it has one, else its goal.
  Vec2 aim() const { return has_waypoint ? waypoint : goal; }
  /// Direction of the goal line, towards aim() [rad]; the current heading when on it.
  double goal_heading() const {
    const Vec2 d = aim() - state.p;
    return d.squaredNorm() > 1e-18 ? heading_of(d) : state.heading;
  }
  /// Straight-line distance to the goal itself [m] (the final approach and arrival use it).
  double goal_distance() const { return (goal - state.p).norm(); }
  /// Distance still to go from p [m]: to aim() and on along the route.
  double distance_to_go_m(const Vec2& p) const { return (aim() - p).norm() + route_rest_m; }
};

using Snapshot = std::vector<RobotView>;

}  // namespace multinav
