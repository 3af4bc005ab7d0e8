#include "coordination/robot_lifecycle.hpp"

#include "engine/trajectory.hpp"

namespace multinav {

std::optional<Course> settled_course(const RobotView& robot, const Params& params) {
  if (robot.phase == RobotPhase::parked) return Course::parked;
  const bool scored = params.partial_coordination == PartialCoordination::scored;
  // Scored coordination keeps the end game committed: a robot braking onto its goal has right
  // of way (others give way to it in the rounds), so it is never pushed off its goal [ours].
  if (robot.phase == RobotPhase::approach && (!params.approach_sees_others || scored)) {
    return Course::approach;
  }
  if (scored && in_approach_range(robot.goal_distance(), robot.state.v, robot.model, params)) {
    return Course::free;
  }
  return std::nullopt;
}

Course open_course(const RobotView& robot, bool has_critical, bool plans_every_interval,
                   const Params& params) {
  if (has_critical) return Course::planned;
  if (robot.phase == RobotPhase::approach) return Course::approach;
  if (plans_every_interval &&
      !in_approach_range(robot.goal_distance(), robot.state.v, robot.model, params)) {
    return Course::planned;  // e.g. ORCA: its constraints hold only if applied every decision
  }
  return Course::free;
}

bool finish_interval(RobotView& robot, RobotMemory& memory, const RobotPlan& plan,
                     const Vec2& position, double duration_s) {
  if (robot.phase == RobotPhase::parked) return false;
  memory.previous = plan.choice;
  const RobotState end = plan.path.state_at(duration_s);
  robot.state = {position, end.heading, end.v};
  if (plan.approach && plan.path.duration() <= duration_s + 1e-9) {
    robot.phase = RobotPhase::parked;
    robot.state.v = 0.0;
    return true;
  }
  if (plan.approach) {
    robot.phase = RobotPhase::approach;
    memory.approach = plan.path.suffix(duration_s);
  } else {
    robot.phase = RobotPhase::moving;
  }
  return false;
}

}  // namespace multinav
