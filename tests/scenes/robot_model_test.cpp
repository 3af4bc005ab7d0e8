// Robot models (scenes/robot_model.hpp): a robot's own body and limits in scene files, their
// validation per robot and field, and the geometry checked with each robot's own radius.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "scene_test_util.hpp"
#include "scenes/robot_model.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

constexpr const char* kSource = "fleet.json";

/// Two robots in a 20 x 10 m arena; robot 4 is big and slow.
json fleet_scene() {
  return json{{"name", "fleet"},
              {"arena", {20.0, 10.0}},
              {"robots",
               {{{"id", 1}, {"start", {2.0, 2.0}}, {"goal", {18.0, 8.0}}},
                {{"id", 4},
                 {"start", {10.0, 5.0}},
                 {"goal", {10.0, 2.0}},
                 {"radius_m", 0.8},
                 {"v_max", 0.2},
                 {"a_min", 0.01},
                 {"a_max", 0.03},
                 {"b_max", 0.1}}}}};
}

Scene parse(const json& doc) {
  return parse_scene(doc.dump(), kSource);
}

TEST(RobotModel, UnsetFieldsComeFromTheParameters) {
  Params params;
  params.v_max = 0.45;
  const Scene scene = parse(fleet_scene());
  const std::vector<RobotModel> models = robot_models(scene, params, kSource);
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[0], (RobotModel{0.5, 0.45, 0.005, 0.05, 0.2}));
  EXPECT_EQ(models[1], (RobotModel{0.8, 0.2, 0.01, 0.03, 0.1}));
  EXPECT_EQ(default_robot_model(params), models[0]);
}

TEST(RobotModel, SceneFilesRoundTripTheFieldsARobotSets) {
  const Scene scene = parse(fleet_scene());
  EXPECT_EQ(scene.robots[0].model, RobotModelOverrides{});
  EXPECT_EQ(scene.robots[1].model.radius_m, 0.8);
  EXPECT_EQ(scene.robots[1].model.b_max, 0.1);
  for (const std::string& text : {scene_to_json(scene).dump(), format_scene(scene)}) {
    const Scene again = parse_scene(text, kSource);
    ASSERT_EQ(again.robots.size(), 2u);
    EXPECT_EQ(again.robots[0].model, scene.robots[0].model);
    EXPECT_EQ(again.robots[1].model, scene.robots[1].model);
  }
  // Only the fields a robot sets are written.
  EXPECT_FALSE(scene_to_json(scene)["robots"][0].contains("radius_m"));
  EXPECT_EQ(scene_to_json(scene)["robots"][1]["v_max"], 0.2);
}

TEST(RobotModel, FieldsMustBeNumbers) {
  json doc = fleet_scene();
  doc["robots"][1]["v_max"] = "fast";
  EXPECT_SCENE_ERROR(parse(doc), "fleet.json", "robot 4: v_max");
}

TEST(RobotModel, EachFieldIsCheckedAgainstItsParametersLimits) {
  struct Case {
    const char* field;
    double value;
    const char* fragment;
  };
  for (const Case& c : {Case{"radius_m", 0.0, "[0.01, 10]"}, Case{"radius_m", 11.0, "[0.01, 10]"},
                        Case{"v_max", 0.0, "(0, 50]"}, Case{"a_max", -1.0, "(0, 10]"},
                        Case{"a_min", -0.1, "[0, a_max]"}, Case{"b_max", 0.0, "(0, 100]"}}) {
    SCOPED_TRACE(std::string(c.field) + " = " + std::to_string(c.value));
    json doc = fleet_scene();
    doc["robots"][1][c.field] = c.value;
    const Scene scene = parse(doc);
    EXPECT_SCENE_ERROR(validate_scene(scene, Params{}, kSource), "fleet.json",
                       "robot 4: " + std::string(c.field), c.fragment);
  }
}

TEST(RobotModel, RelationsAreCheckedPerRobot) {
  json doc = fleet_scene();
  doc["robots"][1]["a_min"] = 0.04;  // above this robot's own a_max of 0.03
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4",
                     "a_min (0.04) must not exceed a_max (0.03)");
  doc = fleet_scene();
  doc["robots"][0]["v_max"] = 0.05;  // below approach_min_speed 0.1
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 1",
                     "approach_min_speed (0.1) must not exceed v_max (0.05)");
  doc = fleet_scene();
  doc["robots"][1]["radius_m"] = 1.7;  // 2 r above d_min_m 3.2
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4",
                     "d_min_m (3.2) must exceed 2 * radius_m (3.4)");
}

TEST(RobotModel, ASpeedAboveTheRobotsOwnTopSpeedIsRefused) {
  json doc = fleet_scene();
  doc["robots"][1]["speed"] = 0.25;  // within the fleet's 0.3, above this robot's 0.2
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4: speed",
                     "[0, v_max = 0.2]");
  doc["robots"][1]["speed"] = 0.2;
  EXPECT_NO_THROW(validate_scene(parse(doc), Params{}, kSource));
}

TEST(RobotModel, WallsAreCheckedWithTheRobotsOwnRadius) {
  json doc = fleet_scene();
  doc["robots"][1]["goal"] = {10.0, 1.5};  // 2 * 0.8 = 1.6 needed, 1.0 would do for the fleet
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4: goal",
                     "closer than 2 * radius_m = 1.6 m");
  doc["robots"][1]["goal"] = {10.0, 1.6};
  EXPECT_NO_THROW(validate_scene(parse(doc), Params{}, kSource));
}

TEST(RobotModel, OverlapsAreCheckedAtTheSumOfTheRadii) {
  // Robot 1 (0.5) starts 1.25 m from robot 4 (0.8): apart for two fleet robots, overlapping here.
  json doc = fleet_scene();
  doc["robots"][0]["start"] = {10.0, 6.25};
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4: start",
                     "overlaps the start of robot 1", "less than r_i + r_j = 1.3 m");
  doc["robots"][0]["start"] = {10.0, 6.5};  // 1.5 m: apart
  EXPECT_NO_THROW(validate_scene(parse(doc), Params{}, kSource));
  doc["robots"][0]["goal"] = {10.0, 3.25};  // 1.25 m from robot 4's goal
  EXPECT_SCENE_ERROR(validate_scene(parse(doc), Params{}, kSource), "robot 4: goal",
                     "too close to the goal of robot 1");
}

TEST(RobotModel, ClearanceMarginsKeepTheFleetsDistancesForAUniformFleet) {
  for (const Preset preset : {Preset::safe, Preset::paper}) {
    const Params p = preset_params(preset);
    const ClearanceMargins m = clearance_margins(p);
    const double r = p.radius_m;
    EXPECT_EQ(m.path(r, r), p.path_clearance_m);
    EXPECT_EQ(m.squeeze(r, r), p.squeeze_clearance_m);
    EXPECT_EQ(m.parked(r, r), p.parked_clearance_m);
    EXPECT_EQ(m.routing, p.route_clearance_m > 0.0);
    if (m.routing) {
      EXPECT_EQ(m.route(r, r), p.route_clearance_m);
    }
  }
  // Exactly, also where a margin and the contact distance add up to another double than the
  // parameter: at radius 0.3, (1.7 - 0.6) + 0.6 != 1.7; at 0.37, (2.9 - 0.74) + 0.74 != 2.9.
  for (const double radius_m : {0.3, 0.37, 0.77}) {
    for (const double clearance_m : {1.3, 1.7, 2.9}) {
      Params p;
      p.radius_m = radius_m;
      p.path_clearance_m = p.squeeze_clearance_m = clearance_m;
      p.parked_clearance_m = p.route_clearance_m = clearance_m;
      const ClearanceMargins m = clearance_margins(p);
      EXPECT_EQ(m.path(radius_m, radius_m), clearance_m) << radius_m;
      EXPECT_EQ(m.squeeze(radius_m, radius_m), clearance_m) << radius_m;
      EXPECT_EQ(m.parked(radius_m, radius_m), clearance_m) << radius_m;
      EXPECT_EQ(m.route(radius_m, radius_m), clearance_m) << radius_m;
    }
  }
  // A pair of other sizes keeps the same room between its disks: 0.3 m for paths in safe.
  const ClearanceMargins m = clearance_margins(preset_params(Preset::safe));
  EXPECT_NEAR(m.path(0.3, 0.8) - (0.3 + 0.8), 0.3, 1e-12);
  EXPECT_NEAR(m.parked(0.3, 0.8), 2.1, 1e-12);
}

}  // namespace
}  // namespace multinav
