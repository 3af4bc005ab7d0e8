// Crowds [ours: not in the paper or SPEC]: which robots are blocked, and parked robots that step
// aside for them. Goals may be as close as the scene format allows, so a parked robot can stand
// where another robot must pass, or next to its goal, closer than any clearance leaves room for;
// and a robot that never moves again makes such a scene unfinishable by construction. As in
// RVO2/ORCA, where an agent at its goal still takes its share of avoiding, a parked robot here
// leaves its goal when a blocked robot needs the space and comes back once the way is free.
#pragma once

#include <optional>
#include <vector>

#include "engine/robot_state.hpp"
#include "engine/spatial_grid.hpp"
#include "scenes/arena.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// Coming this much closer to its goal than ever before is progress [m]: a robot that turns or
/// edges forward by centimetres in a jam has not progressed.
inline constexpr double kProgressM = 0.25;
/// How far beyond the pair's route clearance from the blocked robot's line a robot steps aside
/// [m]: one route cell, so that the route search finds the gap it left; a point that many times
/// farther is tried next when that one is taken.
inline constexpr double kStepAsideExtraM = 0.2;
inline constexpr int kStepAsideTries = 8;
/// A robot at rest this close to its goal has parked [m] (Box2D's tracking error is below 1e-5 m).
inline constexpr double kParkedOnGoalM = 0.01;

/// Blocked, the one rule for it: moving, bound for its home (not stepping aside), and stalled
/// for blocked_after_s; never when blocked_after_s is 0 (off). Right of way (decision rounds) and
/// stepping aside both ask this.
inline bool is_blocked(const RobotView& robot, const Params& params) {
  return params.blocked_after_s > 0.0 && robot.phase != RobotPhase::parked &&
         !robot.stepping_aside && robot.stalled_s >= params.blocked_after_s - 1e-9;
}

/// The robots' homes (the scene's goals), their progress, and who steps aside, interval after
/// interval. Every decision reads the same snapshot, so the order of robots never matters.
class StepAside {
 public:
  StepAside() = default;
  /// Once, before the first interval: the robots' goals are their homes.
  explicit StepAside(const Snapshot& robots);

  /// Before each interval, on the snapshot at its start, `elapsed_s` after the previous call:
  /// every robot's stalled_s moves on (reset when the robot comes kProgressM closer to its home
  /// than ever before, or is parked at home), and a robot at rest within kParkedOnGoalM of its goal
  /// parks. Then, with blocked_after_s > 0, every robot parked
  /// at its home or away from it decides from that snapshot: a robot parked at home that stands
  /// in the way of a blocked robot (within the pair's route clearance of that robot's straight
  /// line to its home, at most d_min_m ahead of it) makes a point beside that line its goal and
  /// moves; a robot away from home goes home (its goal is its home again) once no moving robot
  /// has its home in the way, and steps further aside when it stands in a blocked robot's way
  /// again. Blocked: moving, at home-bound, stalled for blocked_after_s.
  void update(Snapshot& robots, double elapsed_s, const Params& params, const Arena& arena);

  const Vec2& home(int i) const { return homes_[i]; }
  /// Whether robot `robot` (index i) is parked on its home.
  bool at_home(int i, const RobotView& robot) const {
    return robot.phase == RobotPhase::parked && robot.goal == homes_[i];
  }

 private:
  // Where robot i, standing in blocked robot m's way `offset` from its line (within
  // `clearance`), steps aside to; nullopt when nowhere nearby is free.
  std::optional<Vec2> side_point(const Snapshot& robots, int i, int m, double offset,
                                 double clearance, const Params& params, const Arena& arena) const;

  std::vector<Vec2> homes_;
  SpatialGrid homes_grid_;
  std::vector<double> best_m_;
  // The decisions, made from the snapshot before any is applied.
  std::vector<Vec2> next_goal_;
  std::vector<char> changes_;
  std::vector<int> movers_;
  std::vector<Vec2> mover_points_;
  std::vector<char> blocked_;
  SpatialGrid grid_;
  std::vector<Vec2> all_points_;
  SpatialGrid all_grid_;
};

}  // namespace multinav
