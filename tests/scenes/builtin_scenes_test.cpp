// Built-in scenes and the shipped scene library (scenes/library/*.json), which must stay equal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "scene_test_util.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

const std::filesystem::path kLibrary =
    std::filesystem::path(MULTINAV_SOURCE_DIR) / "scenes" / "library";

/// Every built-in scene except "default", which is paper-3 under another name.
std::vector<std::string> shipped_names() {
  std::vector<std::string> names;
  for (const std::string& name : builtin_scene_names()) {
    if (name != "default") names.push_back(name);
  }
  return names;
}

TEST(BuiltinScenes, Names) {
  const std::vector<std::string> expected{"default", "paper-1", "paper-2",  "paper-3", "paper-4",
                                          "paper-5", "head-on", "crossing", "circle-8"};
  EXPECT_EQ(builtin_scene_names(), expected);
}

TEST(BuiltinScenes, EveryOneIsValidUnderBothPresets) {
  for (const std::string& name : builtin_scene_names()) {
    SCOPED_TRACE(name);
    const Scene s = builtin_scene(name);
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.arena_w, 19.95);
    EXPECT_EQ(s.arena_h, 19.95);
    for (const Preset preset : {Preset::safe, Preset::paper}) {
      EXPECT_NO_THROW(validate_scene(s, resolve_params(s, preset, name), name));
    }
  }
}

TEST(BuiltinScenes, PaperScenesAreSeededRandomScenes) {
  for (int k = 1; k <= 5; ++k) {
    RandomSceneDef def;
    def.seed = static_cast<std::uint64_t>(k);
    Scene expected = random_scene(def, preset_params(Preset::safe));
    expected.name = "paper-" + std::to_string(k);
    test::expect_same_scene(builtin_scene(expected.name), expected);
  }
  Scene paper3 = builtin_scene("paper-3");
  paper3.name = "default";
  test::expect_same_scene(builtin_scene("default"), paper3);
  EXPECT_NE(scene_to_json(builtin_scene("paper-1")).at("robots"),
            scene_to_json(builtin_scene("paper-2")).at("robots"));
}

TEST(BuiltinScenes, HeadOnIsExactlySymmetric) {
  const Scene s = builtin_scene("head-on");
  ASSERT_EQ(s.robots.size(), 2u);
  const RobotSpec& a = s.robots[0];
  const RobotSpec& b = s.robots[1];
  EXPECT_EQ(a.start.x(), 3.0);
  EXPECT_EQ(a.start.x() + b.start.x(), s.arena_w);  // mirror images about x = W / 2
  EXPECT_EQ(a.start.y(), s.arena_h / 2);
  EXPECT_EQ(b.start.y(), a.start.y());
  EXPECT_EQ(a.goal, b.start);
  EXPECT_EQ(b.goal, a.start);
  EXPECT_EQ(a.heading_deg, 0.0);
  EXPECT_EQ(b.heading_deg, 180.0);
  EXPECT_EQ(a.speed, b.speed);
}

TEST(BuiltinScenes, CrossingMeetsAtTheCentre) {
  const Scene s = builtin_scene("crossing");
  ASSERT_EQ(s.robots.size(), 4u);
  const Vec2 centre(s.arena_w / 2, s.arena_h / 2);
  std::set<std::pair<int, int>> sides;  // which wall each start is nearest to
  for (const RobotSpec& r : s.robots) {
    SCOPED_TRACE(r.id);
    EXPECT_EQ(r.start + r.goal, 2 * centre);  // the goal is across the centre
    const Vec2 offset = r.start - centre;
    EXPECT_TRUE(offset.x() == 0.0 || offset.y() == 0.0);  // middle of a side
    EXPECT_NEAR(offset.norm(), s.arena_w / 2 - 3.0, 1e-12);
    sides.insert({offset.x() > 0 ? 1 : (offset.x() < 0 ? -1 : 0),
                  offset.y() > 0 ? 1 : (offset.y() < 0 ? -1 : 0)});
    EXPECT_NEAR(wrap_angle(deg_to_rad(r.heading_deg) - heading_of(-offset)), 0.0, 1e-12);
  }
  EXPECT_EQ(sides.size(), 4u);
}

TEST(BuiltinScenes, Circle8) {
  const Scene s = builtin_scene("circle-8");
  ASSERT_EQ(s.robots.size(), 8u);
  const Vec2 centre(s.arena_w / 2, s.arena_h / 2);
  for (const RobotSpec& r : s.robots) {
    EXPECT_NEAR((r.start - centre).norm(), 7.5, 0.01);
    EXPECT_NEAR((r.start + r.goal - 2 * centre).norm(), 0.0, 0.015);
  }
}

TEST(BuiltinScenes, UnknownName) {
  EXPECT_SCENE_ERROR(builtin_scene("paper-6"), "unknown", "paper-6", "head-on");
}

// The shipped files are generated from builtin_scene; set MULTINAV_UPDATE_GENERATED_FILES=1 when
// running this test to rewrite them after changing a built-in scene.
TEST(SceneLibrary, ShippedFilesEqualTheBuiltinScenes) {
  const bool update = std::getenv("MULTINAV_UPDATE_GENERATED_FILES") != nullptr;
  for (const std::string& name : shipped_names()) {
    SCOPED_TRACE(name);
    const std::string path = (kLibrary / (name + ".json")).string();
    if (update) write_file_atomic(path, format_scene(builtin_scene(name)));
    Scene loaded;
    ASSERT_NO_THROW(loaded = load_scene(path)) << path;
    test::expect_same_scene(loaded, builtin_scene(name));
    EXPECT_NO_THROW(load_scene(path, Preset::paper));
  }
}

TEST(SceneLibrary, HoldsNoOtherFiles) {
  std::set<std::string> expected;
  for (const std::string& name : shipped_names()) expected.insert(name + ".json");
  std::set<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(kLibrary)) {
    found.insert(entry.path().filename().string());
  }
  EXPECT_EQ(found, expected);
}

}  // namespace
}  // namespace multinav
