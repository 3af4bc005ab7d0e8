// The state of robots as planners and coordination see it: a frozen snapshot per interval.
#pragma once

#include <vector>

#include "scenes/foundation/geometry.hpp"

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
  Vec2 goal = Vec2::Zero();
  RobotPhase phase = RobotPhase::moving;

  /// The velocity others assume this robot keeps (zero when parked).
  Vec2 velocity() const { return phase == RobotPhase::parked ? Vec2::Zero() : state.velocity(); }
  /// Direction of the goal line [rad]; the current heading when on the goal.
  double goal_heading() const {
    const Vec2 d = goal - state.p;
    return d.squaredNorm() > 1e-18 ? heading_of(d) : state.heading;
  }
  double goal_distance() const { return (goal - state.p).norm(); }
};

using Snapshot = std::vector<RobotView>;

}  // namespace multinav
