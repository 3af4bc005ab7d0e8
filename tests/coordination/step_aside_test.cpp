// Crowds (issue 25): progress, parked robots stepping aside for blocked ones, and whole runs where
// that is the only way home.
#include "coordination/step_aside.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

constexpr double kPi = 3.14159265358979323846;

RobotView robot_at(int id, const Vec2& p, const Vec2& goal, RobotPhase phase) {
  RobotView r;
  r.id = id;
  r.state.p = p;
  r.goal = goal;
  r.phase = phase;
  return r;
}

// Distance of p from the line through a and b.
double off_line(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 u = (b - a).normalized();
  const Vec2 r = p - a;
  return std::abs(u.x() * r.y() - u.y() * r.x());
}

TEST(StepAsideTest, StalledTimeGrowsWithoutProgressAndResetsWithIt) {
  const Params params = preset_params(Preset::safe);
  Snapshot robots{robot_at(1, {2.0, 5.0}, {12.0, 5.0}, RobotPhase::moving)};
  StepAside crowd(robots);
  crowd.update(robots, 0.0, params, Arena{19.95, 19.95});
  EXPECT_EQ(robots[0].stalled_s, 0.0);
  for (int k = 1; k <= 3; ++k) {
    robots[0].state.p.x() += 0.05;  // 0.15 m in all: less than kProgressM
    crowd.update(robots, 2.0, params, Arena{19.95, 19.95});
  }
  EXPECT_DOUBLE_EQ(robots[0].stalled_s, 6.0);
  robots[0].state.p.x() += 1.0;
  crowd.update(robots, 2.0, params, Arena{19.95, 19.95});
  EXPECT_EQ(robots[0].stalled_s, 0.0);
}

TEST(StepAsideTest, ParkedRobotInABlockedRobotsWayStepsAsideAndComesBack) {
  Params params = preset_params(Preset::safe);
  const Arena arena{19.95, 19.95};
  const Vec2 home(8.0, 5.2);
  Snapshot robots{robot_at(1, {5.0, 5.0}, {12.0, 5.0}, RobotPhase::moving),
                  robot_at(2, home, home, RobotPhase::parked)};
  StepAside crowd(robots);
  crowd.update(robots, 0.0, params, arena);
  EXPECT_TRUE(crowd.at_home(1, robots[1])) << "nobody is blocked yet";
  crowd.update(robots, params.blocked_after_s, params, arena);
  ASSERT_GE(robots[0].stalled_s, params.blocked_after_s);
  EXPECT_EQ(robots[1].phase, RobotPhase::moving);
  EXPECT_TRUE(robots[1].stepping_aside);
  EXPECT_FALSE(crowd.at_home(1, robots[1]));
  // Beside the blocked robot's line, on its own side (left: it stood 0.2 m left of the line),
  // farther than the pair's route clearance.
  const double route = clearance_margins(params).route(0.5, 0.5);
  EXPECT_GE(off_line(robots[1].goal, robots[0].state.p, robots[0].goal), route);
  EXPECT_GT(robots[1].goal.y(), home.y());
  // Still in the way while the blocked robot has not passed; home once it has.
  crowd.update(robots, 2.0, params, arena);
  EXPECT_TRUE(robots[1].stepping_aside);
  robots[0].state.p = {11.0, 5.0};
  crowd.update(robots, 2.0, params, arena);
  EXPECT_FALSE(robots[1].stepping_aside);
  EXPECT_EQ(robots[1].goal, home);
}

TEST(StepAsideTest, NothingStepsAsideWhenDisabled) {
  Params params = preset_params(Preset::paper);
  ASSERT_EQ(params.blocked_after_s, 0.0);
  const Vec2 home(8.0, 5.0);
  Snapshot robots{robot_at(1, {5.0, 5.0}, {12.0, 5.0}, RobotPhase::moving),
                  robot_at(2, home, home, RobotPhase::parked)};
  StepAside crowd(robots);
  for (int k = 0; k < 50; ++k) crowd.update(robots, 2.0, params, Arena{19.95, 19.95});
  EXPECT_EQ(robots[1].phase, RobotPhase::parked);
  EXPECT_EQ(robots[0].stalled_s, 0.0);
}

Params params_for(const Scene& scene) {
  Params params = resolve_params(scene, Preset::safe, scene.name);
  validate_scene(scene, params, scene.name);
  return params;
}

// One robot whose goal is ringed by six robots parked 1.6 m around it and 1.6 m apart (the
// spacing of the 64-robot crowd set): nobody can pass between two of them, which takes 2 x 1.2 m.
Scene ringed_goal() {
  Scene scene;
  scene.name = "ringed-goal";
  scene.params = {{"time_limit_s", 2000.0}};
  const Vec2 centre(10.0, 10.0);
  scene.robots.push_back({1, {3.0, 10.0}, centre, 0.0, 0.0, {}});
  for (int k = 0; k < 6; ++k) {
    const double a = k * kPi / 3.0;
    const Vec2 p = centre + 1.6 * Vec2(std::cos(a), std::sin(a));
    scene.robots.push_back({k + 2, p, p, 0.0, 0.0, {}});
  }
  return scene;
}

TEST(StepAsideTest, RingedGoalIsReachedWithoutContact) {
  const Scene scene = ringed_goal();
  Params params = params_for(scene);
  const auto planner = make_planner("nn");
  // At the default (30 s) the blocked robot has walked half round the ring before anyone steps
  // aside, and meets a ring robot that it boxes in itself: it never arrives (known, issue 25).
  // Blocked after 10 s, the robot first in its way steps aside.
  {
    const RunResult late = run_scene(scene, params, *planner, RunOptions{});
    EXPECT_EQ(late.robot_contacts, 0);
    EXPECT_EQ(late.wall_contacts, 0);
  }
  params.blocked_after_s = 10.0;
  const RunResult run = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_TRUE(run.all_reached);
  EXPECT_EQ(run.robot_contacts, 0);
  EXPECT_EQ(run.wall_contacts, 0);
  EXPECT_GT(run.min_clearance_m, 1.0);
  // Someone of the ring left its goal and came back.
  int moved = 0;
  for (std::size_t i = 1; i < run.robots.size(); ++i) moved += run.robots[i].travel_time_s > 0.0;
  EXPECT_GE(moved, 1);

  // Without stepping aside the goal cannot be reached.
  Params frozen = params;
  frozen.blocked_after_s = 0.0;
  const RunResult stuck = run_scene(scene, frozen, *planner, RunOptions{});
  EXPECT_FALSE(stuck.all_reached);
  EXPECT_FALSE(stuck.robots[0].reached);
}

// A random 32-robot scene at 0.08 robots/m^2 with starts and goals at least 2.0 m apart (seed 1
// of a generator outside the repository): before robots blocked in front of their goals got
// priority and parked robots stepped aside, 2 of its robots never arrived.
Scene crowd_32() {
  static constexpr double kRobots[32][5] = {
      {3.41, 16.21, 16.91, 14.29, -102.5}, {14.71, 5.58, 15.52, 10.31, 42.4},
      {9.89, 9.07, 11.08, 8.65, 172.8},    {12.7, 15.16, 2.01, 16.62, 15.4},
      {2.68, 1.51, 11.23, 4.59, 67.7},     {16.0, 8.77, 7.4, 7.21, 58.3},
      {14.68, 1.04, 10.67, 12.19, -86.7},  {8.99, 13.95, 1.5, 5.12, 15.0},
      {5.11, 17.97, 4.18, 11.49, -69.4},   {17.18, 1.55, 15.31, 15.66, -91.3},
      {1.46, 10.72, 5.58, 16.11, -150.7},  {17.86, 7.84, 13.08, 2.49, -78.9},
      {4.89, 8.58, 1.3, 1.26, 174.0},      {1.52, 4.98, 14.56, 5.48, -18.8},
      {5.18, 5.14, 7.18, 2.25, 54.7},      {6.2, 1.39, 4.02, 5.9, 51.6},
      {16.03, 10.99, 13.77, 9.16, 158.7},  {12.53, 4.34, 6.78, 9.5, -39.4},
      {18.82, 16.44, 1.42, 7.94, -69.6},   {3.17, 6.97, 8.56, 4.38, -62.2},
      {15.9, 13.03, 11.87, 15.67, -66.0},  {6.45, 11.55, 3.63, 13.9, 125.0},
      {10.07, 11.57, 4.96, 18.51, 141.7},  {4.11, 10.85, 8.09, 11.34, -71.0},
      {13.62, 13.11, 18.37, 16.72, -59.6}, {7.73, 8.88, 16.77, 1.68, 15.9},
      {9.79, 1.53, 15.71, 18.27, 28.4},    {1.78, 13.63, 17.73, 7.17, 34.5},
      {18.65, 11.65, 9.7, 18.69, -91.8},   {8.07, 4.06, 17.35, 4.82, -172.7},
      {10.02, 18.63, 17.6, 9.22, -92.2},   {15.07, 15.73, 18.41, 3.0, -154.0}};
  Scene scene;
  scene.name = "crowd-32";
  scene.params = {{"time_limit_s", 2000.0}};
  for (int k = 0; k < 32; ++k) {
    const double* r = kRobots[k];
    scene.robots.push_back({k + 1, {r[0], r[1]}, {r[2], r[3]}, r[4], 0.0, {}});
  }
  return scene;
}

TEST(StepAsideTest, Crowd32Completes) {
  const Scene scene = crowd_32();
  const Params params = params_for(scene);
  const auto planner = make_planner("nn");
  const RunResult run = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_TRUE(run.all_reached);
  EXPECT_EQ(run.robot_contacts, 0);
  EXPECT_EQ(run.wall_contacts, 0);
  EXPECT_GT(run.min_clearance_m, 1.0);
}

}  // namespace
}  // namespace multinav
