// A scene: the arena, the robots' starts and goals, and parameter overrides (docs/scene-format.md).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// The fields of the generators' definitions that their errors name (InputError::field), spelled
/// as the command-line options without their dashes, so that `multinav scene` names the option.
inline constexpr std::array<std::string_view, 6> kGeneratorFields{
    "robots", "density", "spacing", "radius-range", "speed-range", "accel-range"};

/// A closed range [lo, hi] of values drawn uniformly (lo <= hi; lo == hi: that one value).
struct ValueRange {
  double lo = 0.0;
  double hi = 0.0;
};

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
  /// Mixed fleets (issue 23): each robot's radius_m [m], v_max [m/s] and a_max [m/s^2] drawn
  /// uniformly from these ranges (each end within the parameter's limits); unset: the fleet's
  /// default. A robot gets a model key only where its value differs from the default; a robot
  /// whose a_max falls below the default a_min gets a_min = a_max.
  std::optional<ValueRange> radius_range_m;
  std::optional<ValueRange> speed_range;
  std::optional<ValueRange> accel_range;
  /// Initial speed of every robot [m/s].
  double speed = 0.0;
};
Scene random_scene(const RandomSceneDef& def, const Params& params);

/// The classic crowd scenes (issue 25; docs/scene-format.md, "Generated scenes", has each rule):
/// every robot of the fleet's default model, at rest, heading for its goal; ids 1..N; a square
/// arena sized to fit the formation with kCrowdWallClearanceM + 2 radii to the walls.
struct CrowdSceneDef {
  /// Number of robots, in [2, kMaxRobots].
  int robots = 8;
  /// Distance between neighbouring starts (and goals) of the formation [m], at least 2 radius_m,
  /// rounded up to the centimetre; unset: kCrowdSpacingPerDMin * d_min_m.
  std::optional<double> spacing_m;
};
/// The default spacing of the crowd scenes, in d_min_m: neighbours 10 % beyond the critical
/// distance, so that no pair starts in critical distance.
inline constexpr double kCrowdSpacingPerDMin = 1.1;
/// Room between a formation and the walls, on top of 2 radii [m].
inline constexpr double kCrowdWallClearanceM = 1.0;
/// Smallest distance between the two rows of the swap scene [m].
inline constexpr double kSwapMinRowsApartM = 10.0;
/// Smallest radius of the circle scene [m], and half the smallest side of the antipodal square.
inline constexpr double kCircleMinRadiusM = 7.0;
inline constexpr double kAntipodalMinSideM = 2.0 * kCircleMinRadiusM;

/// The spacing in force: def.spacing_m, else the default.
double crowd_spacing_m(const CrowdSceneDef& def, const Params& params);

/// Two rows facing each other exchange sides: robots 1..ceil(N/2) in a row on the left, the others
/// on the right, neighbours `spacing` apart; each goes to the slot at its height in the other
/// row. The rows are as far apart as a row is long, at least kSwapMinRowsApartM. "swap-<N>".
Scene swap_scene(const CrowdSceneDef& def, const Params& params);

/// Two perpendicular streams cross the arena centre: robots 1..ceil(N/2) in a block (a near-square
/// grid `spacing` apart, ceil(sqrt(n)) side by side) left of the centre travel along +x to the
/// same block right of it; the others are its mirror image in the diagonal and travel along +y.
/// The blocks of the two streams keep the spacing between them. "flows-<N>".
Scene flows_scene(const CrowdSceneDef& def, const Params& params);

/// Robots evenly along the boundary of a square (from its lower-left corner, counter-clockwise),
/// each going to the point opposite through the centre. Neighbours are at least `spacing` apart
/// in a straight line: the step along the boundary is the spacing when N is a multiple of 4 (the
/// corners are robots), else sqrt(2) times it; the side is at least kAntipodalMinSideM.
/// "antipodal-<N>"; N = 8 is the square of corners and edge midpoints.
Scene antipodal_scene(const CrowdSceneDef& def, const Params& params);

/// Antipodal circle: `robots` evenly spaced on a circle around the arena centre, heading to the
/// centre, each with its goal at the opposite point. `circle_radius_m` <= 0 picks the smallest
/// radius that keeps neighbouring starts kCrowdSpacingPerDMin d_min apart, and at least
/// kCircleMinRadiusM; `arena_side_m` <= 0 picks a square arena leaving 2 radii +
/// kCrowdWallClearanceM between the circle and the walls. Robot ids 1..N, robot k at angle
/// 360 (k - 1) / N deg; name "circle-<N>". Throws SceneError if the result is invalid (robots too
/// close, circle outside the arena).
Scene circle_scene(int robots, double circle_radius_m, const Params& params,
                   double arena_side_m = 0.0);
/// The same with the crowd scenes' definition: the radius keeps neighbouring starts (chords)
/// `spacing` apart, and is at least kCircleMinRadiusM.
Scene circle_scene(const CrowdSceneDef& def, const Params& params);
/// The circle's radius rule [m]: the smallest whose neighbouring starts, a chord 2 R sin(pi / n)
/// apart, are `spacing_m` apart, at least kCircleMinRadiusM, rounded up to the centimetre.
double circle_radius_for(int robots, double spacing_m);

/// Built-in scenes by name: "default", "paper-1".."paper-5", "head-on", "crossing", "circle-8".
/// Throws SceneError for an unknown name.
Scene builtin_scene(const std::string& name);
std::vector<std::string> builtin_scene_names();

}  // namespace multinav
