// Segment kinematics against closed-form distances and times (SPEC section 2).
#include "engine/trajectory.hpp"
#include "../fleet_defaults.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace multinav {
namespace {

Params params() {
  return Params{};
}

TEST(Trajectory, StraightAccelerationMatchesClosedFormUntilTheSpeedCap) {
  const Params p = params();
  const RobotState s{Vec2(1.0, 2.0), 0.0, 0.1};
  const Trajectory traj = make_segment(s, 0.0, 0.05, 10.0, p);
  // v reaches v_max = 0.3 at t = 4 s: distance 0.1*4 + 0.5*0.05*16 = 0.8 m; then 0.3 m/s.
  EXPECT_NEAR(traj.state_at(2.0).p.x(), 1.0 + 0.1 * 2 + 0.5 * 0.05 * 4, 1e-12);
  EXPECT_NEAR(traj.state_at(4.0).v, 0.3, 1e-12);
  EXPECT_NEAR(traj.state_at(10.0).p.x(), 1.0 + 0.8 + 0.3 * 6.0, 1e-12);
  EXPECT_NEAR(traj.state_at(10.0).p.y(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(traj.duration(), 10.0);
}

TEST(Trajectory, ArcAtConstantSpeedStaysOnItsCircle) {
  Params p = params();
  p.omega_max_deg_s = 45.0;
  const double v = 0.2, omega = deg_to_rad(45.0);
  const RobotState s{Vec2(5.0, 5.0), 0.0, v};
  // Turning +90 deg takes 2 s; with zero acceleration the arc has radius v / omega.
  const Trajectory traj = make_segment(s, kPi / 2, 0.0, 2.0, p);
  const Vec2 centre(5.0, 5.0 + v / omega);
  for (double t : {0.3, 1.0, 1.7, 2.0}) {
    const RobotState st = traj.state_at(t);
    EXPECT_NEAR((st.p - centre).norm(), v / omega, 1e-12) << t;
    EXPECT_NEAR(st.heading, omega * t, 1e-12) << t;
  }
  EXPECT_NEAR(traj.state_at(2.0).p.x(), 5.0 + v / omega, 1e-12);
}

TEST(Trajectory, ArcWithAccelerationMatchesNumericalIntegration) {
  Params p = params();
  const RobotState s{Vec2(0.0, 0.0), 0.3, 0.05};
  const Trajectory traj = make_segment(s, 0.3 + 1.2, 0.04, 6.0, p);
  // Euler integration with a tiny step of the same ODE.
  Vec2 q = s.p;
  double psi = s.heading, v = s.v;
  const double dt = 1e-5;
  const double omega = p.omega_max_rad_s();
  for (double t = 0.0; t < 6.0 - 1e-12; t += dt) {
    const double w = t < 1.2 / omega ? omega : 0.0;
    q += dt * v * unit_vector(psi + 0.5 * w * dt);
    psi += w * dt;
    v = std::min(p.v_max, v + 0.04 * dt);
  }
  EXPECT_NEAR((traj.state_at(6.0).p - q).norm(), 0.0, 1e-5);
}

Params uniform_approach() {
  Params p = params();
  p.approach_profile = ApproachProfile::uniform;
  return p;
}

TEST(Trajectory, ApproachBrakesUniformlyAndStopsOnTheGoal) {
  const Params p = uniform_approach();
  const RobotState s{Vec2(2.0, 2.0), 0.4, 0.3};
  const Vec2 goal(4.0, 3.0);
  const double d = (goal - s.p).norm();
  const Trajectory traj = make_approach(s, goal, p);
  EXPECT_NEAR(traj.duration(), 2.0 * d / 0.3, 1e-12);  // T_rem = 2 d / v
  EXPECT_NEAR((traj.end().p - goal).norm(), 0.0, 1e-9);
  EXPECT_NEAR(traj.end().v, 0.0, 1e-12);
  // Halfway in time, uniform braking has covered 3/4 of the distance.
  EXPECT_NEAR((traj.state_at(traj.duration() / 2).p - s.p).norm(), 0.75 * d, 1e-9);
}

TEST(Trajectory, SlowRobotAcceleratesBeforeBraking) {
  const Params p = uniform_approach();
  const RobotState s{Vec2(2.0, 2.0), 0.0, 0.0};
  const Vec2 goal(5.0, 2.0);
  const Trajectory traj = make_approach(s, goal, p);
  EXPECT_NEAR(traj.duration(), straight_line_time(3.0, 0.0, p), 1e-12);
  EXPECT_NEAR((traj.end().p - goal).norm(), 0.0, 1e-9);
}

TEST(Trajectory, StraightLineTimeIsTheTrapezoidBound) {
  const Params p = params();
  // 0 -> 0.3 at 0.05: 6 s, 0.9 m; 0.3 -> 0 at 0.2: 1.5 s, 0.225 m; cruise the rest.
  EXPECT_NEAR(straight_line_time(10.0, 0.0, p), 6.0 + 1.5 + (10.0 - 0.9 - 0.225) / 0.3, 1e-12);
  // Short hop: triangle with peak sqrt(2 d / (1/a + 1/b)).
  const double vp = std::sqrt(2.0 * 0.5 / (1 / 0.05 + 1 / 0.2));
  EXPECT_NEAR(straight_line_time(0.5, 0.0, p), vp / 0.05 + vp / 0.2, 1e-12);
  EXPECT_EQ(straight_line_time(0.0, 0.0, p), 0.0);
}

TEST(Trajectory, SuffixAndTruncationAgreeWithTheWhole) {
  const Params p = params();
  const Trajectory traj = make_segment({Vec2(1, 1), 1.0, 0.1}, -0.5, 0.03, 8.0, p);
  const Trajectory tail = traj.suffix(3.0);
  for (double t : {0.0, 1.0, 4.5}) {
    EXPECT_NEAR((tail.state_at(t).p - traj.state_at(3.0 + t).p).norm(), 0.0, 1e-12);
  }
  const Trajectory head = traj.truncated(3.0);
  EXPECT_NEAR(head.duration(), 3.0, 1e-12);
  EXPECT_NEAR((head.end().p - traj.state_at(3.0).p).norm(), 0.0, 1e-12);
}

TEST(Trajectory, StopBrakesAtBmaxThenTurnsInPlace) {
  const Params p = params();
  const RobotState s{Vec2(3, 3), 0.0, 0.3};
  const Trajectory traj = make_stop(s, kPi / 2, 4.0, p);
  EXPECT_NEAR(traj.state_at(1.5).v, 0.0, 1e-12);
  EXPECT_NEAR(traj.end().p.x(), 3.0 + 0.3 * 0.3 / (2 * 0.2), 1e-12);
  EXPECT_NEAR(traj.end().heading, kPi / 2, 1e-12);  // 90 deg at 45 deg/s takes 2 s of 2.5 left
}

TEST(Trajectory, ApproachRangeFollowsSpec) {
  const Params p = uniform_approach();
  EXPECT_TRUE(in_approach_range(3.2, 0.3, p));
  EXPECT_FALSE(in_approach_range(3.21, 0.3, p));
  // A fast robot starts braking earlier: v^2 / (2 b_max).
  EXPECT_TRUE(in_approach_range(9.0, 2.0, p));
}

TEST(Trajectory, FastestApproachCruisesThenBrakesAtBmax) {
  const Params p = params();
  ASSERT_EQ(p.approach_profile, ApproachProfile::fastest);
  const RobotState s{Vec2(2.0, 2.0), 0.0, 0.3};
  const Vec2 goal(5.0, 2.0);
  const Trajectory traj = make_approach(s, goal, p);
  // 3 m at 0.3 m/s: cruise 2.775 m (9.25 s), brake 0.225 m at 0.2 m/s^2 (1.5 s); uniform braking
  // would take 2 d / v = 20 s.
  EXPECT_NEAR(traj.duration(), 9.25 + 1.5, 1e-12);
  EXPECT_NEAR(traj.duration(), straight_line_time(3.0, 0.3, p), 1e-12);
  EXPECT_NEAR((traj.end().p - goal).norm(), 0.0, 1e-9);
  EXPECT_NEAR(traj.end().v, 0.0, 1e-12);
  EXPECT_NEAR(traj.state_at(9.25).v, 0.3, 1e-12);
}

TEST(Trajectory, FastestApproachStartsAtTheBrakingDistance) {
  Params p = params();
  p.v_max = 1.0;
  const double braking = 1.0 * 1.0 / (2 * p.b_max);  // 2.5 m
  const double slack = 1.0 * p.check_step_s;         // one check step at 1 m/s
  EXPECT_TRUE(in_approach_range(braking + slack, 1.0, p));
  EXPECT_FALSE(in_approach_range(braking + slack + 0.01, 1.0, p));
  EXPECT_FALSE(in_approach_range(3.0, 0.3, p));  // d_min no longer starts it
  // A slow robot within a diameter of its goal commits to it.
  EXPECT_TRUE(in_approach_range(2.0 * p.radius_m, 0.0, p));
  EXPECT_FALSE(in_approach_range(2.0 * p.radius_m + 0.01, 0.0, p));
}

TEST(Trajectory, RestTurnInPlaceWaitsForTheWholeTurn) {
  Params p = params();
  p.rest_turn = RestTurn::in_place;
  const RobotState s{Vec2(5, 5), 0.0, 0.0};
  const Trajectory traj = make_segment(s, kPi, 0.05, 8.0, p);  // 180 deg at 45 deg/s: 4 s
  EXPECT_NEAR((traj.state_at(4.0).p - s.p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(traj.state_at(4.0).heading, kPi, 1e-12);
  EXPECT_NEAR(traj.state_at(8.0).v, 0.05 * 4.0, 1e-12);
}

TEST(Trajectory, RestTurnArcAcceleratesOnceTheTargetIsAQuarterTurnAway) {
  const Params p = params();
  ASSERT_EQ(p.rest_turn, RestTurn::arc);
  const RobotState s{Vec2(5, 5), 0.0, 0.0};
  const Trajectory traj = make_segment(s, kPi, 0.05, 8.0, p);
  // In place for the first 90 deg (2 s), then accelerating through the last 90 deg.
  EXPECT_NEAR((traj.state_at(2.0).p - s.p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(traj.state_at(4.0).heading, kPi, 1e-12);
  EXPECT_NEAR(traj.state_at(4.0).v, 0.05 * 2.0, 1e-12);
  EXPECT_NEAR(traj.state_at(8.0).v, 0.05 * 6.0, 1e-12);
  // The spiral stays within centimetres of the start, and ends ahead along the target heading.
  EXPECT_LT((traj.state_at(4.0).p - s.p).norm(), 0.1);
  EXPECT_LT(traj.state_at(8.0).p.x(), s.p.x() - 0.5);
  // A turn of 90 deg or less accelerates from the start.
  const Trajectory quarter = make_segment(s, kPi / 2, 0.05, 8.0, p);
  EXPECT_NEAR(quarter.state_at(2.0).v, 0.1, 1e-12);
}

TEST(Trajectory, MaxSpeedIsTheFastestKnot) {
  Trajectory t(RobotState{Vec2(1.0, 1.0), 0.0, 0.1});
  EXPECT_EQ(t.max_speed(), 0.1);  // no pieces: the start
  t.append({2.0, 0.0, 0.1});      // to 0.3 m/s
  t.append({1.0, 0.2, -0.1});     // braking on an arc to 0.2 m/s
  EXPECT_EQ(t.max_speed(), t.state_at(2.0).v);
  EXPECT_NEAR(t.max_speed(), 0.3, 1e-12);
  const Trajectory stop = make_stop(RobotState{Vec2(5.0, 5.0), 1.0, 0.25}, 0.0, 4.0, params());
  EXPECT_EQ(stop.max_speed(), 0.25);
}

TEST(Trajectory, LeavesArenaWhenTheIntervalGoesFurtherOutThanItStarts) {
  Params p = params();
  p.dt_s = 2.0;
  p.check_step_s = 0.25;
  const Arena arena{10.0, 10.0};
  const double r = p.radius_m;
  // Straight east at 0.1 m/s from 0.15 m inside the disk's band: 0.2 m in 2 s crosses the wall.
  const RobotState s{Vec2(10.0 - r - 0.15, 5.0), 0.0, 0.1};
  const Trajectory east(s);
  Trajectory path = east;
  path.append({p.dt_s, 0.0, 0.0});
  EXPECT_TRUE(leaves_arena(path, p, arena, 0.0));
  EXPECT_TRUE(leaves_arena(path, p, arena, Arena::kPlanGapM));
  // Stopping 0.12 m further: inside without the gap, within the gap with it.
  Trajectory shorter = east;
  shorter.append({1.2, 0.0, 0.0});
  EXPECT_FALSE(leaves_arena(shorter, p, arena, 0.0));
  EXPECT_TRUE(leaves_arena(shorter, p, arena, Arena::kPlanGapM));
  // Already out: moving back in, or holding still, does not count.
  Trajectory back(RobotState{Vec2(10.0 - r + 0.1, 5.0), kPi, 0.1});
  back.append({p.dt_s, 0.0, 0.0});
  EXPECT_FALSE(leaves_arena(back, p, arena, Arena::kPlanGapM));
}

}  // namespace
}  // namespace multinav
