// A robot's life cycle over the run (SPEC 2): moving, planning every interval; then the final
// approach, braking onto its goal; then parked, an obstacle for the others. The one place where a
// phase turns into what the robot does in an interval (its course), and where an executed interval
// moves the phase on: the interval planner and the run loop both go through here.
#pragma once

#include <optional>

#include "coordination/interval_planner.hpp"
#include "engine/robot_state.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// What a robot does in one interval.
enum class Course {
  parked,    ///< holds its place
  approach,  ///< goes on with its committed final approach (RobotMemory::approach)
  free,      ///< no critical robot: heads for its goal, starting the approach when in range
  planned,   ///< asks its planner
};

/// The course the robot's phase settles without looking at the others: parked robots stay;
/// a committed approach goes on; scored coordination keeps the end game committed. nullopt: the
/// course depends on the robot's most critical robot (open_course).
std::optional<Course> settled_course(const RobotView& robot, const Params& params);

/// The course of a robot whose phase left it open: planned when it has a critical robot; else an
/// approaching robot goes on with its approach; else free, unless its planner plans every
/// interval and it is not yet in approach range.
Course open_course(const RobotView& robot, bool has_critical, bool plans_every_interval,
                   const Params& params);

/// Moves the robot's life cycle on after an interval of `duration_s` in which it followed `plan`
/// and ended at `position` (the executor's): its new state (heading and speed from the plan), the
/// choice the next interval's hysteresis reads, and its phase: an approach that ends within the
/// interval parks it, one that goes on is kept in `memory` as seen from the next interval's
/// start. A parked robot stays as it is. Returns true when the robot parked in this interval,
/// plan.path.duration() into it.
bool finish_interval(RobotView& robot, RobotMemory& memory, const RobotPlan& plan,
                     const Vec2& position, double duration_s);

}  // namespace multinav
