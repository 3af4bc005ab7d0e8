// Mixed fleets (issue 23) in whole runs: the report gives each robot's model, and a robot that
// sets the fleet's defaults explicitly runs exactly as one that sets nothing.
#include <gtest/gtest.h>

#include <string>

#include "coordination/partial_coordination.hpp"
#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "engine/critical.hpp"
#include "planners/planner.hpp"

namespace multinav {
namespace {

std::string report_of(const Scene& scene, const std::string& planner_name = "pfm") {
  const Params params = resolve_params(scene, Preset::safe, scene.name);
  validate_scene(scene, params, scene.name);
  const auto planner = make_planner(planner_name);
  const RunResult result = run_scene(scene, params, *planner, RunOptions{});
  const ReportHeader header{planner_name, Strategy::two, Preset::safe, /*timings=*/false};
  return report_text(report_to_json(scene, params, header, result));
}

TEST(FleetReport, DefaultsSetExplicitlyGiveTheSameReportBytes) {
  const Scene plain = builtin_scene("crossing");
  Scene explicit_defaults = plain;
  const Params safe = preset_params(Preset::safe);
  for (RobotSpec& r : explicit_defaults.robots) {
    r.model = {safe.radius_m, safe.v_max, safe.a_min, safe.a_max, safe.b_max};
  }
  EXPECT_NE(scene_to_json(plain), scene_to_json(explicit_defaults));
  EXPECT_EQ(report_of(plain), report_of(explicit_defaults));
}

TEST(FleetReport, ARobotsOwnModelIsReportedWhereItDiffersFromTheFleets) {
  Scene scene = builtin_scene("crossing");
  scene.robots[0].model.radius_m = 0.4;
  scene.robots[0].model.v_max = 0.25;
  const nlohmann::json report = nlohmann::json::parse(report_of(scene));
  const nlohmann::json& first = report["robots"][0];
  EXPECT_EQ(first["radius_m"], 0.4);
  EXPECT_EQ(first["v_max"], 0.25);
  EXPECT_FALSE(first.contains("a_max"));
  EXPECT_FALSE(report["robots"][1].contains("radius_m"));
  EXPECT_EQ(report["params"]["radius_m"], 0.5);
}

/// A big slow carrier and a small fast robot (the extremes: radius 0.8 / 0.3 m, v_max
/// 0.2 / 0.5 m/s, a_max 0.03 / 0.08 m/s^2) in the default arena.
Scene big_and_small(Vec2 big_start, Vec2 big_goal, Vec2 small_start, Vec2 small_goal) {
  Scene scene;
  scene.name = "big-and-small";
  RobotSpec big{1, big_start, big_goal, 0.0, 0.0, {}};
  big.heading_deg = rad_to_deg(heading_of(big_goal - big_start));
  big.model = {0.8, 0.2, 0.005, 0.03, 0.1};
  RobotSpec small{2, small_start, small_goal, 0.0, 0.0, {}};
  small.heading_deg = rad_to_deg(heading_of(small_goal - small_start));
  small.model = {0.3, 0.5, 0.005, 0.08, 0.2};
  scene.robots = {big, small};
  return scene;
}

void expect_clean_run(const Scene& scene, const std::string& planner_name) {
  SCOPED_TRACE(scene.name + " with " + planner_name);
  const Params params = resolve_params(scene, Preset::safe, scene.name);
  validate_scene(scene, params, scene.name);
  const auto planner = make_planner(planner_name);
  const RunResult r = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_EQ(r.robot_contacts, 0);
  EXPECT_EQ(r.wall_contacts, 0);
  EXPECT_TRUE(r.all_reached);
  // The pair kept apart by more than the sum of the radii all the way.
  EXPECT_GT(r.min_clearance_m, 0.8 + 0.3);
  // Each robot's own limits: the small fast robot's straight-line bound is the shorter.
  EXPECT_LT(r.robots[1].straight_line_time_s, r.robots[0].straight_line_time_s);
}

TEST(FleetRuns, BigSlowAndSmallFastHeadOn) {
  const Scene s = big_and_small({3, 10}, {17, 10}, {17, 10.2}, {3, 10.2});
  for (const char* planner : {"nn", "orca"}) expect_clean_run(s, planner);
}

TEST(FleetRuns, BigSlowAndSmallFastCrossing) {
  const Scene s = big_and_small({3, 10}, {17, 10}, {10, 3}, {10, 17});
  for (const char* planner : {"nn", "orca"}) expect_clean_run(s, planner);
}

TEST(FleetRuns, SmallFastOvertakesBigSlow) {
  const Scene s = big_and_small({6, 10}, {17, 10}, {2, 10}, {18, 13});
  for (const char* planner : {"nn", "orca"}) expect_clean_run(s, planner);
}

TEST(FleetClearances, EachPairKeepsItsMarginOverTheSumOfItsRadii) {
  const Params params = preset_params(Preset::safe);
  RobotView big, small, fleet;
  big.model.radius_m = 0.8;
  small.model.radius_m = 0.3;
  big.state.p = Vec2(2, 10);
  small.state.p = Vec2(12, 10);
  fleet.state.p = Vec2(12, 4);
  big.goal = Vec2(18, 10);
  small.goal = Vec2(2, 10.5);
  fleet.goal = Vec2(12, 16);
  // Scored: the path separation, 0.3 m over r_i + r_j (1.3 m for two fleet robots).
  EXPECT_NEAR(required_clearance(big, small, params), 0.8 + 0.3 + 0.3, 1e-12);
  EXPECT_NEAR(required_clearance(small, big, params), 0.8 + 0.3 + 0.3, 1e-12);
  EXPECT_NEAR(required_clearance(fleet, small, params), 0.5 + 0.3 + 0.3, 1e-12);
  RobotView fleet2 = fleet;
  fleet2.state.p = Vec2(4, 4);
  EXPECT_EQ(required_clearance(fleet, fleet2, params), params.path_clearance_m);
  // From a parked robot: the squeeze clearance, 0.2 m over r_i + r_j.
  small.phase = RobotPhase::parked;
  EXPECT_NEAR(required_clearance(big, small, params), 0.8 + 0.3 + 0.2, 1e-12);
  // The critical test's end-game clearance: the parked clearance, 1 m over r_i + r_j.
  EXPECT_NEAR(pair_clearance(big, small, params), 0.8 + 0.3 + 1.0, 1e-12);
  fleet2.phase = RobotPhase::parked;
  EXPECT_EQ(pair_clearance(fleet, fleet2, params), params.parked_clearance_m);
}

TEST(FleetClearances, TheNeighbourSearchCoversTheFastestRobot) {
  const Params params = preset_params(Preset::safe);
  Snapshot robots(2);
  robots[1].model.v_max = 0.5;
  const FleetBounds fleet = fleet_bounds(robots);
  EXPECT_EQ(fleet.v_max, 0.5);
  EXPECT_EQ(neighbor_radius(params, fleet), params.pfm_rho0_m + 2.0 * 0.5 * params.horizon_s);
}

}  // namespace
}  // namespace multinav
