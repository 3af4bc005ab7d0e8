// Built-in scenes. The files in scenes/library/ are these scenes written out; a test keeps the two
// identical, so edit here and regenerate the files (docs/scene-format.md says how).
#include <utility>

#include "scenes/scene.hpp"

namespace multinav {
namespace {

constexpr double kArenaSideM = 19.95;
/// Distance of the head-on and crossing starts from their side wall [m].
constexpr double kWallOffsetM = 3.0;
constexpr double kCircle8RadiusM = 7.5;
constexpr int kPaperScenes = 5;
/// The paper's Figure 2 shows its third scenario.
constexpr int kDefaultPaperScene = 3;

Scene paper_scene(int k) {
  RandomSceneDef def;
  def.robots = 8;
  def.seed = static_cast<std::uint64_t>(k);
  def.arena_w = def.arena_h = kArenaSideM;
  Scene scene = random_scene(def, preset_params(Preset::safe));
  scene.name = "paper-" + std::to_string(k);
  return scene;
}

RobotSpec robot(int id, Vec2 start, Vec2 goal, double heading_deg) {
  RobotSpec r;
  r.id = id;
  r.start = start;
  r.goal = goal;
  r.heading_deg = heading_deg;
  return r;
}

Scene square_scene(std::string name) {
  Scene scene;
  scene.name = std::move(name);
  scene.arena_w = scene.arena_h = kArenaSideM;
  return scene;
}

/// Two robots swapping places along the horizontal centre line, facing each other. Mirror
/// symmetric about x = W/2 exactly: kWallOffsetM + (W - kWallOffsetM) == W in doubles.
Scene head_on_scene() {
  Scene scene = square_scene("head-on");
  const double y = scene.arena_h / 2.0;
  const double left = kWallOffsetM;
  const double right = scene.arena_w - kWallOffsetM;
  scene.robots = {robot(1, {left, y}, {right, y}, 0.0), robot(2, {right, y}, {left, y}, 180.0)};
  return scene;
}

/// Four robots from the middle of each side to the middle of the opposite side: they all meet at
/// the centre (a plus-shaped crossing).
Scene crossing_scene() {
  Scene scene = square_scene("crossing");
  const double cx = scene.arena_w / 2.0;
  const double cy = scene.arena_h / 2.0;
  const double left = kWallOffsetM;
  const double right = scene.arena_w - kWallOffsetM;
  const double bottom = kWallOffsetM;
  const double top = scene.arena_h - kWallOffsetM;
  scene.robots = {
      robot(1, {left, cy}, {right, cy}, 0.0),
      robot(2, {cx, bottom}, {cx, top}, 90.0),
      robot(3, {right, cy}, {left, cy}, 180.0),
      robot(4, {cx, top}, {cx, bottom}, -90.0),
  };
  return scene;
}

Scene circle8_scene() {
  Scene scene = circle_scene(8, kCircle8RadiusM, preset_params(Preset::safe), kArenaSideM);
  scene.name = "circle-8";
  return scene;
}

}  // namespace

std::vector<std::string> builtin_scene_names() {
  std::vector<std::string> names{"default"};
  for (int k = 1; k <= kPaperScenes; ++k) names.push_back("paper-" + std::to_string(k));
  names.insert(names.end(), {"head-on", "crossing", "circle-8"});
  return names;
}

Scene builtin_scene(const std::string& name) {
  if (name == "default") {
    Scene scene = paper_scene(kDefaultPaperScene);
    scene.name = "default";
    return scene;
  }
  for (int k = 1; k <= kPaperScenes; ++k) {
    if (name == "paper-" + std::to_string(k)) return paper_scene(k);
  }
  if (name == "head-on") return head_on_scene();
  if (name == "crossing") return crossing_scene();
  if (name == "circle-8") return circle8_scene();
  std::string known;
  for (const std::string& n : builtin_scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw SceneError("unknown built-in scene \"" + name + "\" (known: " + known + ")");
}

}  // namespace multinav
