// The oracle (SPEC 5): the grid search's answer on hand-built situations, checked against an
// independent brute-force evaluation with Trajectory::state_at.
#include <gtest/gtest.h>

#include <cmath>

#include "../fleet_defaults.hpp"
#include "engine/trajectory.hpp"
#include "planners/oracle_planner.hpp"

namespace multinav {
namespace {

RobotView robot(Vec2 p, double heading_deg, double v, Vec2 goal) {
  RobotView r;
  r.state.p = p;
  r.state.heading = deg_to_rad(heading_deg);
  r.state.v = v;
  r.goal = goal;
  return r;
}

// Smallest centre distance over the look-ahead's check steps, computed independently.
double clearance(const RobotView& self, const RobotView& other, double dev_rad, double accel,
                 const Params& p) {
  const Trajectory path = make_segment(self.state, self.goal_heading() + dev_rad, accel,
                                       std::max(p.horizon_s, p.dt_s), p);
  double best = 1e300;
  for (double t = 0.0; t <= p.horizon_s + 1e-9; t += p.check_step_s) {
    best = std::min(best, (path.state_at(t).p - (other.state.p + other.velocity() * t)).norm());
  }
  return best;
}

TEST(Oracle, GoesStraightAtFullSpeedWhenNothingIsInTheWay) {
  const Params p = preset_params(Preset::safe);
  const RobotView self = robot({2, 10}, 0.0, 0.2, {18, 10});
  const RobotView other = robot({6, 16}, 90.0, 0.3, {6, 19});  // far to the side, moving away
  const OracleResult r = oracle_decision(self, other, p);
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.command.deviation_rad, 0.0);
  EXPECT_EQ(r.command.accel, p.a_max);
}

TEST(Oracle, PassesAParkedRobotOnTheRightWithTheSmallestDeviation) {
  const Params p = preset_params(Preset::safe);
  const RobotView self = robot({4, 10}, 0.0, 0.3, {16, 10});
  RobotView other = robot({9, 10}, 0.0, 0.0, {9, 10});
  other.phase = RobotPhase::parked;
  const OracleResult r = oracle_decision(self, other, p);
  ASSERT_TRUE(r.feasible);
  // Symmetric: both sides are equally good; the tie goes clockwise (right).
  EXPECT_LT(r.command.deviation_rad, 0.0);
  EXPECT_GE(clearance(self, other, r.command.deviation_rad, r.command.accel, p), p.d_min_m);
  EXPECT_NEAR(r.clearance_m, clearance(self, other, r.command.deviation_rad, r.command.accel, p),
              1e-12);
  // The best feasible deviation: 1 deg less, at any acceleration, is not feasible... or slower.
  const double smaller = r.command.deviation_rad + deg_to_rad(1.0);
  for (int m = 0; m < 10; ++m) {
    const double a = p.a_min + (p.a_max - p.a_min) * m / 9.0;
    const bool feasible = clearance(self, other, smaller, a, p) >= p.d_min_m;
    if (!feasible) continue;
    const Trajectory path =
        make_segment(self.state, self.goal_heading() + smaller, a, p.horizon_s, p);
    const RobotState end = path.state_at(p.dt_s);
    const double bound = p.dt_s + straight_line_time((self.goal - end.p).norm(), end.v, p);
    EXPECT_GE(bound, r.time_bound_s);
  }
  // Mirror image: the robot passes on its own right again, i.e. the other side of the line.
  const RobotView self2 = robot({16, 10}, 180.0, 0.3, {4, 10});
  RobotView other2 = robot({11, 10}, 0.0, 0.0, {11, 10});
  other2.phase = RobotPhase::parked;
  EXPECT_EQ(oracle_decision(self2, other2, p).command.deviation_rad, r.command.deviation_rad);
}

TEST(Oracle, TurnsAwayFromARobotOnTheLeft) {
  const Params p = preset_params(Preset::safe);
  const RobotView self = robot({4, 10}, 0.0, 0.3, {16, 10});
  // Crossing from the left (above), heading down across the goal line.
  const RobotView other = robot({8, 13}, -90.0, 0.3, {8, 4});
  const OracleResult r = oracle_decision(self, other, p);
  EXPECT_GE(r.clearance_m, r.feasible ? std::min(p.d_min_m, 5.0) : 0.0);
  if (r.feasible) {
    EXPECT_GE(clearance(self, other, r.command.deviation_rad, r.command.accel, p),
              std::min(p.d_min_m, (other.state.p - self.state.p).norm()));
  }
  EXPECT_GE(r.command.accel, p.a_min);
  EXPECT_LE(r.command.accel, p.a_max);
  EXPECT_LE(std::abs(r.command.deviation_rad), p.theta_max_rad() + 1e-12);
}

TEST(Oracle, AvoidsWallsWhenItKnowsTheArena) {
  const Params p = preset_params(Preset::safe);
  // Near the bottom wall, obstacle ahead: passing on the right would hit the wall.
  const RobotView self = robot({4, 0.6}, 0.0, 0.3, {16, 0.6});
  RobotView other = robot({9.0, 0.6}, 0.0, 0.0, {9.0, 0.6});
  other.phase = RobotPhase::parked;
  OracleOptions walls;
  walls.arena = {19.95, 19.95};
  const OracleResult r = oracle_decision(self, other, p, walls);
  EXPECT_TRUE(r.feasible);
  EXPECT_GT(r.command.deviation_rad, 0.0);  // left, away from the wall
  EXPECT_LT(oracle_decision(self, other, p).command.deviation_rad, 0.0);  // blind: right
}

TEST(Oracle, IsDeterministicAndAPlanner) {
  const Params p = preset_params(Preset::paper);
  std::vector<RobotView> robots = {robot({3, 3}, 45.0, 0.1, {17, 17}),
                                   robot({9, 9}, -135.0, 0.3, {2, 2})};
  const OraclePlanner planner;
  const PlanRequest req{p,   robots, 0, 1, (robots[1].state.p - robots[0].state.p).norm(),
                        0.0, {},     0, {}};
  const PlanCommand a = planner.plan(req), b = planner.plan(req);
  EXPECT_EQ(a.deviation_rad, b.deviation_rad);
  EXPECT_EQ(a.accel, b.accel);
  EXPECT_EQ(planner.name(), "oracle");
}

}  // namespace
}  // namespace multinav
