// A scene: the arena, the robots' starts and goals, and parameter overrides (docs/scene-format.md).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/arena.hpp"
#include "scenes/foundation/geometry.hpp"
#include "scenes/foundation/input_error.hpp"
#include "scenes/params.hpp"
#include "scenes/robot_model.hpp"

namespace multinav {

struct RobotSpec {
  /// Robot number, unique in the scene, in [0, 2^31).
  int id = 0;
  /// Start position [m], inside the arena and at least 2 of its radii from every wall.
  Vec2 start = Vec2::Zero();
  /// Goal position [m], same limits as the start.
  Vec2 goal = Vec2::Zero();
  /// Initial heading [deg], counter-clockwise from +x, any finite value (wrapped).
  double heading_deg = 0.0;
  /// Initial speed [m/s], in [0, its v_max].
  double speed = 0.0;
  /// The robot's own body and limits where it sets them (scenes/robot_model.hpp); the rest comes
  /// from the parameters in force.
  RobotModelOverrides model;
};

struct Scene {
  std::string name = "unnamed";
  /// Arena width and height [m], each in (0, 1e6]; origin at the lower-left corner.
  double arena_w = 19.95;
  double arena_h = 19.95;
  /// Parameter overrides as given in the file ("params" object), applied over the preset.
  nlohmann::json params = nlohmann::json::object();
  std::vector<RobotSpec> robots;

  Arena arena() const { return {arena_w, arena_h}; }
};

/// A bad scene: the message names the file (or source), the robot or field, and the problem.
/// The input error of every file (input_error.hpp), under the name scene code has always used.
using SceneError = InputError;

/// Largest scene accepted (robots) and largest scene file [bytes]; documented in the README.
inline constexpr std::size_t kMaxRobots = 200000;
inline constexpr std::size_t kMaxSceneFileBytes = 64u << 20;
/// Largest arena side [m] accepted.
inline constexpr double kMaxArenaSideM = 1e6;
/// The allowed arena sides as messages and help name them: "(0, 1e6]".
std::string arena_side_allowed();

/// Parses a scene from JSON text. `source` names the file in messages. Checks syntax, keys, types
/// and finiteness; throws SceneError. Geometry is checked by validate_scene.
Scene parse_scene(const std::string& text, const std::string& source);

/// Reads and parses a scene file, then validates it with its own params over `preset`.
Scene load_scene(const std::string& path, Preset preset = Preset::safe);

/// Checks every robot's model (robot_models) and the geometry against it: starts and goals 2 of
/// the robot's radii from the walls, no two starts or goals closer than r_i + r_j, speeds within
/// each robot's v_max. Throws SceneError naming `source`, the robot id, the field and the problem.
void validate_scene(const Scene& scene, const Params& params, const std::string& source);

/// Resolves the parameters in force: preset defaults, then the scene's overrides. Throws
/// SceneError.
Params resolve_params(const Scene& scene, Preset preset, const std::string& source);

/// The same from `defaults` instead of a bare preset: the one place where parameters are layered
/// (preset, then the planner's declared defaults, planners/planner.hpp: planner_preset_params;
/// then the scene's params). `defaults_name` names them in messages, e.g. "preset safe, planner
/// orca". Throws SceneError.
Params resolve_params(const Scene& scene, const Params& defaults, const std::string& defaults_name,
                      const std::string& source);

nlohmann::json scene_to_json(const Scene& scene);

/// The same JSON as scene_to_json, laid out for people: keys in the documented order, one robot per
/// line. parse_scene(format_scene(s)) reproduces s exactly.
std::string format_scene(const Scene& scene);

/// Random scene of the paper's setting (SPEC 1): random starts, goals and headings, all 2 radii
/// from the walls. By default starts are at least d_min apart and goals at least
/// parked_clearance_m apart (and 2 radii); `spacing_m` > 0 keeps both starts and goals that far
/// apart instead (crowds, issue 25). Deterministic in `seed`. Throws SceneError if the definition
/// is bad or the robots cannot be placed. docs/scene-format.md ("Generated scenes") has the rules.
struct RandomSceneDef {
  /// Number of robots, in [1, kMaxRobots].
  int robots = 8;
  std::uint64_t seed = 1;
  /// Arena size [m]; <= 0 (both) picks the arena from `density_per_m2`, or the paper's density
  /// (8 robots on 19.95 x 19.95 m) when that is 0 too.
  double arena_w = 19.95;
  double arena_h = 19.95;
  /// Robots per square metre of arena, > 0: a square arena of side sqrt(robots / density),
  /// rounded to 0.01 m (the arena must then be left <= 0).
  std::optional<double> density_per_m2;
  /// Smallest centre distance between two starts and between two goals [m], at least 2 radius_m;
  /// unset: the paper's rule (starts d_min_m, goals max(parked_clearance_m, 2 radius_m) apart).
  std::optional<double> spacing_m;
  /// Initial speed of every robot [m/s].
  double speed = 0.0;
};
Scene random_scene(const RandomSceneDef& def, const Params& params);

/// Antipodal circle: `robots` evenly spaced on a circle around the arena centre, heading to the
/// centre, each with its goal at the opposite point. `circle_radius_m` <= 0 picks the smallest
/// radius that keeps neighbouring starts d_min apart with 10 % to spare, and at least 7 m;
/// `arena_side_m` <= 0 picks a square arena leaving 2 radii + 1 m between the circle and the walls.
/// Robot ids 1..N, robot k at angle 360 (k - 1) / N deg; name "circle-<N>". Throws SceneError if
/// the result is invalid (robots too close, circle outside the arena).
Scene circle_scene(int robots, double circle_radius_m, const Params& params,
                   double arena_side_m = 0.0);

/// Built-in scenes by name: "default", "paper-1".."paper-5", "head-on", "crossing", "circle-8".
/// Throws SceneError for an unknown name.
Scene builtin_scene(const std::string& name);
std::vector<std::string> builtin_scene_names();

}  // namespace multinav
