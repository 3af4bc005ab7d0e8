// validate_scene, resolve_params and load_scene: geometry against the parameters in force.
#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "scene_test_util.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

constexpr const char* kSource = "arena-test.json";

RobotSpec robot(int id, Vec2 start, Vec2 goal, double speed = 0.0) {
  RobotSpec r;
  r.id = id;
  r.start = start;
  r.goal = goal;
  r.speed = speed;
  return r;
}

/// Three well separated robots in a 20 x 10 m arena.
Scene good_scene() {
  Scene s;
  s.name = "validate";
  s.arena_w = 20.0;
  s.arena_h = 10.0;
  s.robots = {robot(1, {2, 2}, {18, 8}), robot(5, {10, 5}, {10, 2}), robot(9, {18, 8}, {2, 8})};
  return s;
}

void validate(const Scene& s, const Params& p = Params{}) {
  validate_scene(s, p, kSource);
}

TEST(ValidateScene, AcceptsAGoodScene) {
  EXPECT_NO_THROW(validate(good_scene()));
  Scene s = good_scene();
  s.robots[1].goal = s.robots[1].start;  // a goal on its own start is allowed
  s.robots[0].speed = 0.3;               // == v_max
  s.robots[2].heading_deg = 7200.5;      // any finite heading
  EXPECT_NO_THROW(validate(s));
}

TEST(ValidateScene, AcceptsStartExactlyTwoRadiiFromTheWalls) {
  Scene s = good_scene();
  s.robots[0].start = Vec2(1.0, 1.0);
  s.robots[2].start = Vec2(19.0, 9.0);
  EXPECT_NO_THROW(validate(s));
}

TEST(ValidateScene, RejectsStartOutsideTheArena) {
  Scene s = good_scene();
  s.robots[1].start = Vec2(25.0, 5.0);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "start", "outside");
  s.robots[1].start = Vec2(5.0, -0.5);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "start", "outside");
}

TEST(ValidateScene, RejectsGoalOutsideTheArena) {
  Scene s = good_scene();
  s.robots[2].goal = Vec2(5.0, 10.5);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 9", "goal", "outside");
}

TEST(ValidateScene, RejectsStartNearAWall) {
  Scene s = good_scene();
  s.robots[1].start = Vec2(10.0, 0.99);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "start", "wall");
  s.robots[1].start = Vec2(19.5, 5.0);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "start", "wall");
}

TEST(ValidateScene, RejectsGoalNearAWall) {
  Scene s = good_scene();
  s.robots[0].goal = Vec2(0.5, 5.0);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 1", "goal", "wall");
}

TEST(ValidateScene, WallMarginFollowsTheRadiusInForce) {
  Scene s = good_scene();
  s.robots[0].start = Vec2(1.5, 1.5);
  EXPECT_NO_THROW(validate(s));
  Params big;
  big.radius_m = 0.8;
  EXPECT_SCENE_ERROR(validate(s, big), kSource, "robot 1", "wall", "1.6");
}

TEST(ValidateScene, RejectsOverlappingStarts) {
  Scene s = good_scene();
  s.robots[2].start = Vec2(10.9, 5.3);  // 0.95 m from robot 5's start
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 9", "start", "overlaps", "robot 5");
  s.robots[2].start = Vec2(11.0, 5.0);  // exactly 2 radii: touching is not overlapping
  EXPECT_NO_THROW(validate(s));
}

TEST(ValidateScene, RejectsGoalsTooCloseToPark) {
  Scene s = good_scene();
  s.robots[2].goal = Vec2(17.5, 7.5);  // 0.71 m from robot 1's goal
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 9", "goal", "robot 1", "parked");
}

TEST(ValidateScene, RejectsNegativeSpeed) {
  Scene s = good_scene();
  s.robots[1].speed = -0.1;
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "speed", "range");
}

TEST(ValidateScene, RejectsSpeedAboveVMax) {
  Scene s = good_scene();
  s.robots[1].speed = 0.31;
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 5", "speed", "v_max");
  Params fast;
  fast.v_max = 1.0;
  EXPECT_NO_THROW(validate(s, fast));
}

TEST(ValidateScene, RejectsScenesBuiltBadlyInCode) {
  Scene s = good_scene();
  s.robots[1].id = -4;
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot at index 1", "range");
  s = good_scene();
  s.robots[2].id = 1;
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 1", "duplicate");
  s = good_scene();
  s.robots.clear();
  EXPECT_SCENE_ERROR(validate(s), kSource, "robots", "empty");
  s = good_scene();
  s.arena_w = 0.0;
  EXPECT_SCENE_ERROR(validate(s), kSource, "arena", "range");
  s = good_scene();
  s.robots[0].heading_deg = std::numeric_limits<double>::infinity();
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 1", "heading_deg", "finite");
  Params inconsistent;
  inconsistent.d_min_m = 0.5;
  EXPECT_SCENE_ERROR(validate(good_scene(), inconsistent), kSource, "params", "d_min_m");
}

TEST(ValidateScene, ChecksManyRobotsQuickly) {
  // 40000 robots on a 1.5 m lattice: all pairs would be 8e8 distance checks.
  Scene s;
  s.arena_w = s.arena_h = 301.0;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      const Vec2 p(1.0 + 1.5 * i, 1.0 + 1.5 * j);
      s.robots.push_back(robot(i * 200 + j, p, p));
    }
  }
  EXPECT_NO_THROW(validate(s));
  s.robots.back().goal = s.robots.front().goal + Vec2(0.4, 0.4);
  EXPECT_SCENE_ERROR(validate(s), kSource, "robot 39999", "goal", "robot 0");
}

TEST(ResolveParams, SceneOverridesPreset) {
  Scene s = good_scene();
  s.params = {{"dt_s", 4}, {"v_max", 0.5}};
  const Params paper = resolve_params(s, Preset::paper, kSource);
  EXPECT_EQ(paper.dt_s, 4.0);        // scene beats preset
  EXPECT_EQ(paper.horizon_s, 16.0);  // preset where the scene is silent
  EXPECT_EQ(paper.rounds, 1);
  EXPECT_EQ(paper.v_max, 0.5);
  const Params safe = resolve_params(s, Preset::safe, kSource);
  EXPECT_EQ(safe.dt_s, 4.0);
  EXPECT_EQ(safe.horizon_s, 8.0);
  EXPECT_EQ(safe.rounds, 10);
  s.params = json::object();
  EXPECT_EQ(resolve_params(s, Preset::paper, kSource).dt_s, 16.0);
}

TEST(ResolveParams, RejectsBadOverrides) {
  Scene s = good_scene();
  s.params = {{"rounds", "three"}};
  EXPECT_SCENE_ERROR(resolve_params(s, Preset::safe, kSource), kSource, "params.rounds", "integer");
  s.params = {{"a_min", 0.1}};  // above a_max = 0.05
  EXPECT_SCENE_ERROR(resolve_params(s, Preset::safe, kSource), kSource, "params", "a_min", "a_max");
  s.params = {{"radius_m", 2}};  // 2 r = 4 > d_min
  EXPECT_SCENE_ERROR(resolve_params(s, Preset::paper, kSource), kSource, "params", "d_min_m",
                     "paper");
  s.params = {{"approach_min_speed", 0.2}, {"v_max", 0.1}};
  EXPECT_SCENE_ERROR(resolve_params(s, Preset::safe, kSource), kSource, "approach_min_speed");
}

class LoadScene : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_.file(name);
    write_file_atomic(path, text);
    return path;
  }
  test::TempDir dir_;
};

TEST_F(LoadScene, ReadsValidatesAndNamesAfterTheFile) {
  Scene s = good_scene();
  const std::string path = write("my-arena.json", [&] {
    json j = scene_to_json(s);
    j.erase("name");
    return j.dump();
  }());
  const Scene loaded = load_scene(path);
  EXPECT_EQ(loaded.name, "my-arena");
  s.name = "my-arena";
  test::expect_same_scene(loaded, s);
}

TEST_F(LoadScene, ErrorsNameTheFile) {
  const std::string syntax = write("syntax.json", "{\"arena\": ");
  EXPECT_SCENE_ERROR(load_scene(syntax), syntax, "invalid JSON");
  Scene s = good_scene();
  s.robots[1].start = Vec2(30, 5);
  const std::string outside = write("outside.json", scene_to_json(s).dump());
  EXPECT_SCENE_ERROR(load_scene(outside), outside, "robot 5", "outside");
}

TEST_F(LoadScene, ValidatesWithTheSceneParamsOverThePreset) {
  Scene s = good_scene();
  s.robots[1].speed = 0.4;
  s.params = {{"v_max", 0.5}};
  const std::string fast = write("fast.json", scene_to_json(s).dump());
  EXPECT_NO_THROW(load_scene(fast));
  s.params = {{"radius_m", 1.2}};  // start (2, 2) is now too close to the walls
  const std::string big = write("big.json", scene_to_json(s).dump());
  EXPECT_SCENE_ERROR(load_scene(big), big, "robot 1", "wall");
  s.params = {{"a_min", 0.1}};
  const std::string relation = write("relation.json", scene_to_json(s).dump());
  EXPECT_SCENE_ERROR(load_scene(relation, Preset::paper), relation, "a_min");
}

TEST_F(LoadScene, FileErrorsPropagate) {
  EXPECT_THROW(load_scene(dir_.file("missing.json")), FileError);
  EXPECT_THROW(load_scene(dir_.path().string()), FileError);
}

}  // namespace
}  // namespace multinav
