// Mixed fleets (issue 23) in whole runs: the report gives each robot's model, and a robot that
// sets the fleet's defaults explicitly runs exactly as one that sets nothing.
#include <gtest/gtest.h>

#include <string>

#include "coordination/report.hpp"
#include "coordination/run.hpp"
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

}  // namespace
}  // namespace multinav
