// Lack of progress (issue 25): the monitor's rule on hand-fed intervals (who is stuck, since
// when, behind whom, which stuck robots block each other), and a run that cannot finish by
// construction (two robots swapping ends of a corridor too narrow to pass) against one that
// does.
#include "coordination/progress.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "coordination/simulation.hpp"
#include "planners/planner.hpp"

namespace multinav {
namespace {

/// Robots on the x axis with goals at x = 100, at the given x.
Snapshot line_of(std::initializer_list<double> xs) {
  Snapshot robots;
  int id = 1;
  for (const double x : xs) {
    RobotView r;
    r.id = id++;
    r.state.p = Vec2(x, 0.0);
    r.goal = Vec2(100.0, 0.0);
    robots.push_back(r);
  }
  return robots;
}

const ProgressRule kRule{0.5, 10.0};

TEST(ProgressRule, DerivedFromRadiusAndInterval) {
  Params params;
  params.radius_m = 0.4;
  params.dt_s = 2.0;
  EXPECT_DOUBLE_EQ(ProgressRule::of(params).progress_m, 0.4);
  EXPECT_DOUBLE_EQ(ProgressRule::of(params).window_s, 30.0);
  params.dt_s = 16.0;
  EXPECT_DOUBLE_EQ(ProgressRule::of(params).window_s, 64.0);
}

TEST(ProgressRule, RefusesValuesOutsideItsLimits) {
  const Snapshot robots = line_of({0.0});
  EXPECT_THROW(ProgressMonitor(robots, 0.0, ProgressRule{0.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(ProgressMonitor(robots, 0.0, ProgressRule{0.5, -1.0}), std::invalid_argument);
  EXPECT_THROW(ProgressMonitor(robots, 0.0, ProgressRule{0.5, 2e6}), std::invalid_argument);
  ProgressMonitor monitor(robots, 0.0, kRule);
  EXPECT_THROW(monitor.observe(1.0, line_of({0.0, 1.0}), {}), std::invalid_argument);
}

TEST(ProgressMonitor, StuckAfterTheWindowWithoutProgressOfTheStep) {
  // Robot 0 gains 0.3 m every 2 s (progress every other interval); robot 1 gains 0.4 m once and
  // then stands; robot 2 stands behind robot 1.
  Snapshot robots = line_of({0.0, 10.0, 8.0});
  ProgressMonitor monitor(robots, 0.0, kRule);
  const std::vector<int> blockers = {-1, -1, 1};
  for (int k = 1; k <= 6; ++k) {
    robots[0].state.p.x() += 0.3;
    if (k == 1) robots[1].state.p.x() += 0.4;  // less than progress_m: not progress
    monitor.observe(2.0 * k, robots, blockers);
  }
  EXPECT_FALSE(monitor.stuck(0));
  EXPECT_DOUBLE_EQ(monitor.since_s(0), 12.0) << "0.6 m gained by t = 4, 8, 12";
  EXPECT_TRUE(monitor.stuck(1));
  EXPECT_DOUBLE_EQ(monitor.since_s(1), 0.0);
  EXPECT_TRUE(monitor.stuck(2));
  EXPECT_EQ(monitor.behind(2), std::vector<int>{1});
  EXPECT_TRUE(monitor.behind(1).empty());
  const std::vector<StuckRobot> stuck = monitor.stuck_robots();
  ASSERT_EQ(stuck.size(), 2u);
  EXPECT_EQ(stuck[0].robot, 1);
  EXPECT_DOUBLE_EQ(stuck[0].position.x(), 10.4);
  EXPECT_EQ(stuck[1].robot, 2);
  EXPECT_EQ(stuck[1].behind, std::vector<int>{1});
  EXPECT_TRUE(monitor.stuck_groups().empty()) << "robot 1 is not behind robot 2";
}

TEST(ProgressMonitor, ExactlyTheWindowMakesAStuckRobotAndProgressEndsIt) {
  Snapshot robots = line_of({0.0});
  ProgressMonitor monitor(robots, 0.0, kRule);
  monitor.observe(8.0, robots, {});
  EXPECT_FALSE(monitor.stuck(0));
  monitor.observe(10.0, robots, {});
  EXPECT_TRUE(monitor.stuck(0));
  robots[0].state.p.x() += 0.5;
  monitor.observe(12.0, robots, {});
  EXPECT_FALSE(monitor.stuck(0));
  EXPECT_DOUBLE_EQ(monitor.since_s(0), 12.0);
}

TEST(ProgressMonitor, BlockersOlderThanTheWindowOrTheLastProgressAreForgotten) {
  Snapshot robots = line_of({0.0, 20.0, 30.0});
  ProgressMonitor monitor(robots, 0.0, kRule);
  monitor.observe(2.0, robots, std::vector<int>{1, -1, -1});
  for (int k = 2; k <= 6; ++k) monitor.observe(2.0 * k, robots, std::vector<int>{2, -1, -1});
  EXPECT_EQ(monitor.behind(0), (std::vector<int>{1, 2})) << "both within 10 s of t = 12";
  monitor.observe(14.0, robots, std::vector<int>{2, -1, -1});
  EXPECT_EQ(monitor.behind(0), std::vector<int>{2}) << "robot 1 was last seen at t = 2";
  robots[0].state.p.x() += 1.0;
  monitor.observe(16.0, robots, std::vector<int>{-1, -1, -1});
  EXPECT_TRUE(monitor.behind(0).empty()) << "progress starts a new stall";
}

TEST(ProgressMonitor, ArrivedRobotsAreNeverStuckButCanBeWhatOthersAreBehind) {
  Snapshot robots = line_of({0.0, 99.0});
  robots[1].phase = RobotPhase::parked;
  ProgressMonitor monitor(robots, 0.0, kRule);
  for (int k = 1; k <= 5; ++k) monitor.observe(2.0 * k, robots, std::vector<int>{1, 0});
  EXPECT_TRUE(monitor.stuck(0));
  EXPECT_FALSE(monitor.stuck(1));
  EXPECT_EQ(monitor.behind(0), std::vector<int>{1});
  EXPECT_TRUE(monitor.stuck_groups().empty());
}

TEST(ProgressMonitor, ARobotThatLeftItsHomeToMakeWayCountsAgainFromWhenItLeft) {
  // Robot 1 is parked at home (x = 100), steps aside to a side point and stays parked there:
  // it has not arrived, so it becomes stuck one window after it left (at 4 s), not before.
  Snapshot robots = line_of({0.0, 100.0});
  robots[1].phase = RobotPhase::parked;
  ProgressMonitor monitor(robots, 0.0, kRule);
  monitor.observe(2.0, robots, {});
  EXPECT_FALSE(monitor.stuck(1));
  robots[1].phase = RobotPhase::moving;
  robots[1].goal = Vec2(100.0, 2.0);
  monitor.observe(4.0, robots, {});
  robots[1].state.p = Vec2(100.0, 2.0);
  robots[1].phase = RobotPhase::parked;
  for (int k = 3; k <= 8; ++k) {
    monitor.observe(2.0 * k, robots, {});
    EXPECT_EQ(monitor.stuck(1), 2.0 * k >= 14.0) << 2.0 * k;
  }
  EXPECT_DOUBLE_EQ(monitor.since_s(1), 4.0);
  // Back home and parked there: arrived again.
  robots[1].state.p = Vec2(100.0, 0.0);
  robots[1].goal = Vec2(100.0, 0.0);
  monitor.observe(18.0, robots, {});
  EXPECT_FALSE(monitor.stuck(1));
}

TEST(ProgressMonitor, MutuallyBlockingStuckRobotsFormGroups) {
  // 0 -> 1 -> 2 -> 0: a ring; 3 <-> 4: a pair; 5 -> 0: behind the ring, not in it; 6 <-> 7, but 7
  // still progresses: no group.
  Snapshot robots = line_of({0, 10, 20, 30, 40, 50, 60, 70});
  ProgressMonitor monitor(robots, 0.0, kRule);
  const std::vector<int> blockers = {1, 2, 0, 4, 3, 0, 7, 6};
  for (int k = 1; k <= 5; ++k) {
    robots[7].state.p.x() += 1.0;
    monitor.observe(2.0 * k, robots, blockers);
  }
  EXPECT_EQ(monitor.stuck_robots().size(), 7u);
  EXPECT_FALSE(monitor.stuck(7));
  const std::vector<std::vector<int>> groups = monitor.stuck_groups();
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(groups[1], (std::vector<int>{3, 4}));
}

/// Two robots swapping the ends of a corridor 2 diameters wide: no motion lets them pass, so
/// the run cannot finish, whatever the coordination does.
Scene corridor_swap() {
  Scene scene;
  scene.name = "corridor-swap";
  scene.arena_w = 12.0;
  scene.arena_h = 2.0;
  scene.params = {{"time_limit_s", 120}};
  for (const int id : {1, 2}) {
    RobotSpec robot;
    robot.id = id;
    robot.start = Vec2(id == 1 ? 1.0 : 11.0, 1.0);
    robot.goal = Vec2(id == 1 ? 11.0 : 1.0, 1.0);
    robot.heading_deg = id == 1 ? 0.0 : 180.0;
    scene.robots.push_back(robot);
  }
  return scene;
}

struct Ran {
  Scene scene;
  Params params;
  RunResult result;
};

Ran run_default(const Scene& scene) {
  Ran out{scene, resolve_params(scene, Preset::safe, scene.name), {}};
  validate_scene(out.scene, out.params, scene.name);
  const std::unique_ptr<Planner> planner = make_planner(default_planner_name());
  out.result = run_scene(out.scene, out.params, *planner, RunOptions{});
  return out;
}

TEST(ProgressRun, ACorridorSwapEndsWithBothRobotsStuckBehindEachOther) {
  const Ran ran = run_default(corridor_swap());
  const RunResult& r = ran.result;
  ASSERT_FALSE(r.all_reached);
  ASSERT_EQ(r.stuck.size(), 2u);
  EXPECT_EQ(r.stuck[0].robot, 0);
  EXPECT_EQ(r.stuck[1].robot, 1);
  EXPECT_EQ(r.stuck[0].behind, std::vector<int>{1});
  EXPECT_EQ(r.stuck[1].behind, std::vector<int>{0});
  // The times of the default coordination (they move with it, as the goldens do): robot 1
  // stopped getting closer at 24 s, robot 2, pushed back and forth, at 52 s.
  EXPECT_DOUBLE_EQ(r.stuck[0].since_s, 24.0);
  EXPECT_DOUBLE_EQ(r.stuck[1].since_s, 52.0);
  for (const StuckRobot& s : r.stuck) {
    EXPECT_LE(s.since_s, r.end_time_s - ProgressRule::of(ran.params).window_s);
    // Between the two starts, in the corridor.
    EXPECT_GT(s.position.x(), 1.0);
    EXPECT_LT(s.position.x(), 11.0);
  }
  EXPECT_LT(r.stuck[0].position.x(), r.stuck[1].position.x()) << "they never passed";

  const nlohmann::json report =
      report_to_json(ran.scene, ran.params, {"nn", Strategy::two, Preset::safe, false}, r);
  ASSERT_TRUE(report.contains("stuck"));
  const nlohmann::json& stuck = report["stuck"];
  ASSERT_EQ(stuck.size(), 2u);
  EXPECT_EQ(stuck[0]["id"], 1);
  EXPECT_EQ(stuck[0]["behind"], nlohmann::json::array({2}));
  EXPECT_EQ(stuck[1]["id"], 2);
  EXPECT_EQ(stuck[1]["since_s"], 52.0);
  EXPECT_NEAR(stuck[1]["position"][0].get<double>(), r.stuck[1].position.x(), 1e-4);
}

TEST(ProgressRun, TheSimulationsMonitorIsWhatTheResultReports) {
  const Scene scene = corridor_swap();
  const Params params = resolve_params(scene, Preset::safe, scene.name);
  const std::unique_ptr<Planner> planner = make_planner(default_planner_name());
  Simulation sim(scene, params, *planner);
  int first_stuck_interval = -1;
  std::vector<StuckRobot> first_stuck;
  while (!sim.done()) {
    sim.step();
    EXPECT_DOUBLE_EQ(sim.progress().time_s(), sim.time_s());
    if (first_stuck_interval < 0 && !sim.progress().stuck_robots().empty()) {
      first_stuck_interval = sim.intervals_run();
      first_stuck = sim.progress().stuck_robots();
    }
  }
  // Robot 2 first: no progress from 20 s on, stuck 30 s later (it got closer once more at 52 s,
  // pushed along by robot 1, which then stood from 24 s).
  EXPECT_EQ(first_stuck_interval, 25);
  ASSERT_EQ(first_stuck.size(), 1u);
  EXPECT_EQ(first_stuck[0].robot, 1);
  EXPECT_DOUBLE_EQ(first_stuck[0].since_s, 20.0);
  EXPECT_EQ(first_stuck[0].behind, std::vector<int>{0});
  const std::vector<std::vector<int>> groups = sim.progress().stuck_groups();
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1}));
  const RunResult r = sim.finish();
  EXPECT_EQ(r.stuck.size(), 2u);
}

TEST(ProgressRun, ACompleteRunHasNoStuckRobotsAndNoStuckField) {
  const Ran ran = run_default(builtin_scene("crossing"));
  ASSERT_TRUE(ran.result.all_reached);
  EXPECT_TRUE(ran.result.stuck.empty());
  const nlohmann::json report =
      report_to_json(ran.scene, ran.params, {"nn", Strategy::two, Preset::safe, false}, ran.result);
  EXPECT_FALSE(report.contains("stuck"));
}

}  // namespace
}  // namespace multinav
