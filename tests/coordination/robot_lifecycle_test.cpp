// The robot life cycle: which course a phase settles, and how an executed interval moves it on.
#include "coordination/robot_lifecycle.hpp"
#include "../fleet_defaults.hpp"

#include <gtest/gtest.h>

#include "engine/trajectory.hpp"

namespace multinav {
namespace {

RobotView robot_at(const Vec2& p, const Vec2& goal, double v, RobotPhase phase) {
  RobotView r;
  r.id = 1;
  r.state = {p, 0.0, v};
  r.goal = goal;
  r.phase = phase;
  return r;
}

TEST(RobotLifecycle, ThePhaseSettlesParkedAndCommittedCourses) {
  Params p = preset_params(Preset::safe);
  p.partial_coordination = PartialCoordination::scored;
  const Vec2 far(18.0, 5.0), near(5.2, 5.0);
  EXPECT_EQ(settled_course(robot_at({5, 5}, far, 0.2, RobotPhase::parked), p), Course::parked);
  EXPECT_EQ(settled_course(robot_at({5, 5}, far, 0.2, RobotPhase::approach), p), Course::approach);
  // Scored: a moving robot within approach range is free without looking at the others.
  EXPECT_EQ(settled_course(robot_at({5, 5}, near, 0.2, RobotPhase::moving), p), Course::free);
  EXPECT_FALSE(settled_course(robot_at({5, 5}, far, 0.2, RobotPhase::moving), p).has_value());
  // Tangent coordination with approach_sees_others: an approach stays open to a critical robot.
  p.partial_coordination = PartialCoordination::tangent;
  p.approach_sees_others = true;
  EXPECT_FALSE(settled_course(robot_at({5, 5}, far, 0.2, RobotPhase::approach), p).has_value());
  EXPECT_FALSE(settled_course(robot_at({5, 5}, near, 0.2, RobotPhase::moving), p).has_value());
}

TEST(RobotLifecycle, AnOpenCourseDependsOnTheCriticalRobotAndThePlanner) {
  const Params p = preset_params(Preset::safe);
  const RobotView moving = robot_at({5, 5}, {18, 5}, 0.2, RobotPhase::moving);
  const RobotView approaching = robot_at({5, 5}, {18, 5}, 0.2, RobotPhase::approach);
  const RobotView arriving = robot_at({5, 5}, {5.2, 5}, 0.2, RobotPhase::moving);
  EXPECT_EQ(open_course(moving, true, false, p), Course::planned);
  EXPECT_EQ(open_course(approaching, false, true, p), Course::approach);
  EXPECT_EQ(open_course(moving, false, false, p), Course::free);
  EXPECT_EQ(open_course(moving, false, true, p), Course::planned);
  EXPECT_EQ(open_course(arriving, false, true, p), Course::free);
}

TEST(RobotLifecycle, AnApproachEndingInTheIntervalParksTheRobot) {
  const Params p = preset_params(Preset::safe);
  RobotView r = robot_at({5, 5}, {5.3, 5}, 0.1, RobotPhase::moving);
  RobotMemory memory;
  RobotPlan plan;
  plan.path = make_approach(r.state, r.goal, p);
  plan.approach = true;
  plan.choice = {true, 0.5, 0.25};
  const double dt = plan.path.duration() + 0.5;
  EXPECT_TRUE(finish_interval(r, memory, plan, Vec2(5.29, 5.0), dt));
  EXPECT_EQ(r.phase, RobotPhase::parked);
  EXPECT_EQ(r.state.p, Vec2(5.29, 5.0));  // the executor's position, not the plan's
  EXPECT_EQ(r.state.v, 0.0);
  EXPECT_TRUE(memory.previous.coordinated);
  // Parked robots stay as they are.
  const RobotState parked = r.state;
  EXPECT_FALSE(finish_interval(r, memory, RobotPlan{}, Vec2(9.0, 9.0), dt));
  EXPECT_EQ(r.state.p, parked.p);
  EXPECT_EQ(r.phase, RobotPhase::parked);
}

TEST(RobotLifecycle, ALongerApproachIsKeptFromTheNextIntervalsStart) {
  const Params p = preset_params(Preset::safe);
  RobotView r = robot_at({5, 5}, {9, 5}, 0.3, RobotPhase::moving);
  RobotMemory memory;
  RobotPlan plan;
  plan.path = make_approach(r.state, r.goal, p);
  plan.approach = true;
  const double dt = 1.0;
  ASSERT_GT(plan.path.duration(), dt);
  const Vec2 end = plan.path.state_at(dt).p;
  EXPECT_FALSE(finish_interval(r, memory, plan, end, dt));
  EXPECT_EQ(r.phase, RobotPhase::approach);
  EXPECT_EQ(r.state.v, plan.path.state_at(dt).v);
  EXPECT_EQ(memory.approach.start().p, end);
  EXPECT_NEAR(memory.approach.duration(), plan.path.duration() - dt, 1e-12);
  // Not an approach: back to (or still) moving.
  RobotPlan straight;
  straight.path = make_segment(r.state, 0.0, p.a_max, dt, p);
  EXPECT_FALSE(finish_interval(r, memory, straight, straight.path.end().p, dt));
  EXPECT_EQ(r.phase, RobotPhase::moving);
}

}  // namespace
}  // namespace multinav
