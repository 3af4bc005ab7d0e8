// Generated scenes: random scenes of the paper's setting and antipodal circles.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "scenes/foundation/json_input.hpp"
#include "scenes/foundation/point_grid.hpp"
#include "scenes/foundation/rng.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

/// The paper's density: 8 robots on a 19.95 m square.
constexpr double kPaperArenaSideM = 19.95;
constexpr int kPaperRobots = 8;

/// Tries per start or goal before the density is declared impossible. Random sequential placement
/// at the paper's density accepts a point in a few tries; 10000 failures in a row mean the arena
/// is (nearly) full, and bound the time spent finding that out.
constexpr int kMaxAttemptsPerPoint = 10000;

/// Files show coordinates to the centimetre and headings to a tenth of a degree; rounding here
/// (and checking the constraints after it) makes the written file the scene that was checked.
double round_to_cm(double v) {
  return std::round(v * 100.0) / 100.0;
}

double round_to_mm(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

double round_heading_deg(double deg) {
  double h = std::round(deg * 10.0) / 10.0;
  if (h >= 180.0) h -= 360.0;
  if (h < -180.0) h += 360.0;
  return h + 0.0;  // turns -0 into +0, so files never show "-0.0"
}

void check_count(int robots, const std::string& name) {
  if (robots < 1 || static_cast<std::size_t>(robots) > kMaxRobots) {
    throw SceneError(name + ": robots: " + std::to_string(robots) + " is out of range [1, " +
                     std::to_string(kMaxRobots) + "]");
  }
}

void check_params_or_throw(const Params& params, const std::string& name) {
  if (const std::string problem = check_params(params); !problem.empty()) {
    throw SceneError(name + ": params: " + problem);
  }
}

/// The smallest centre distance random placement keeps between robots i and j: the rule of one
/// kind of point (starts or goals), from the two robots' radii.
struct Spacing {
  /// The distance for every pair [m], or 0.
  double floor_m = 0.0;
  /// Whether the pair also keeps its parked clearance (goals by default).
  bool parked = false;
  ClearanceMargins margins;

  double pair_m(double r_i, double r_j) const {
    const double d = std::max(floor_m, r_i + r_j);
    return parked ? std::max(d, margins.parked(r_i, r_j)) : d;
  }
};

/// `radii.size()` points, point i uniform in [2 r_i, W - 2 r_i] x [2 r_i, H - 2 r_i], rounded to
/// the centimetre, pairwise at least `spacing.pair_m(r_i, r_j)` apart. Expected O(count) with the
/// hash grid.
std::vector<Vec2> place_points(Rng& rng, const std::vector<double>& radii, const Spacing& spacing,
                               const char* what, const Scene& scene) {
  const std::size_t count = radii.size();
  const double largest_radius = *std::max_element(radii.begin(), radii.end());
  const double cell_m = spacing.pair_m(largest_radius, largest_radius);
  detail::PointGrid grid(cell_m, count);
  std::vector<Vec2> points;
  points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double r_i = radii[i];
    const double lo = 2.0 * r_i;
    const double hi_x = scene.arena_w - lo;
    const double hi_y = scene.arena_h - lo;
    const auto too_close = [&](const Vec2& p) {
      return [&, p](int j, const Vec2& q) {
        const double d = spacing.pair_m(r_i, radii[static_cast<std::size_t>(j)]);
        return (q - p).squaredNorm() < d * d;
      };
    };
    bool placed = false;
    for (int attempt = 0; attempt < kMaxAttemptsPerPoint && !placed; ++attempt) {
      const Vec2 p(round_to_cm(rng.uniform(lo, hi_x)), round_to_cm(rng.uniform(lo, hi_y)));
      if (p.x() < lo || p.x() > hi_x || p.y() < lo || p.y() > hi_y) continue;
      if (grid.find_first(p, too_close(p)) >= 0) continue;
      grid.insert(static_cast<int>(i), p);
      points.push_back(p);
      placed = true;
    }
    if (!placed) {
      const double smallest_radius = *std::min_element(radii.begin(), radii.end());
      const double smallest = spacing.pair_m(smallest_radius, smallest_radius);
      throw SceneError(scene.name + ": could not place the " + what + " of robot " +
                       std::to_string(i + 1) + " after " + std::to_string(kMaxAttemptsPerPoint) +
                       " attempts: " + std::to_string(count) + " " + what + "s at least " +
                       number_text(smallest) + " m apart do not fit in the " +
                       number_text(scene.arena_w) + " x " + number_text(scene.arena_h) +
                       " m arena (too dense: lower the spacing or the density, or enlarge the "
                       "arena)");
    }
  }
  return points;
}

/// One drawn field of a mixed fleet: the option that names it, where it lives, its rounding.
struct DrawnField {
  const char* option;
  std::optional<ValueRange> RandomSceneDef::*range;
  std::optional<double> RobotModelOverrides::*field;
  double RobotModel::*model;
  /// Values are rounded to 1 / scale (the nearest double to a decimal of that many places).
  double scale;
  /// Index of the field's own random stream (derive_seed), so that drawing one field leaves
  /// the others, and the geometry, where they were.
  std::uint64_t stream;
};

constexpr std::array<DrawnField, 3> kDrawnFields{{
    {"radius-range", &RandomSceneDef::radius_range_m, &RobotModelOverrides::radius_m,
     &RobotModel::radius_m, 1e3, 1},
    {"speed-range", &RandomSceneDef::speed_range, &RobotModelOverrides::v_max, &RobotModel::v_max,
     1e3, 2},
    {"accel-range", &RandomSceneDef::accel_range, &RobotModelOverrides::a_max, &RobotModel::a_max,
     1e4, 3},
}};

/// Sets one drawn value on a robot's overrides: the key only where it differs from the default,
/// and a_min lowered to a_max where the default a_min would exceed it.
void set_drawn(RobotModelOverrides& overrides, const DrawnField& f, double value,
               const RobotModel& fleet) {
  if (value != fleet.*f.model) overrides.*f.field = value;
  if (f.field == &RobotModelOverrides::a_max && value < fleet.a_min) overrides.a_min = value;
}

/// Each robot's drawn model fields; empty overrides when no range is given. Both ends of every
/// range are checked as a robot's model first, so a bad range is named by its option.
std::vector<RobotModelOverrides> draw_models(const RandomSceneDef& def, const Params& params,
                                             const Scene& scene) {
  std::vector<RobotModelOverrides> out(static_cast<std::size_t>(def.robots));
  const RobotModel fleet = default_robot_model(params);
  for (const DrawnField& f : kDrawnFields) {
    const std::optional<ValueRange>& range = def.*f.range;
    if (!range) continue;
    if (!(range->lo <= range->hi)) {
      throw SceneError(scene.name, f.option,
                       "the range [" + number_text(range->lo) + ", " + number_text(range->hi) +
                           "] is empty: its first value must not exceed its second");
    }
    for (const double end : {range->lo, range->hi}) {
      RobotModelOverrides probe;
      set_drawn(probe, f, end, fleet);
      std::string problem;
      robot_model(params, probe, problem);
      if (!problem.empty()) {
        throw SceneError(scene.name, f.option, number_text(end) + ": " + problem);
      }
    }
    Rng rng(derive_seed(def.seed, f.stream));
    for (RobotModelOverrides& overrides : out) {
      const double drawn = std::round(rng.uniform(range->lo, range->hi) * f.scale) / f.scale;
      set_drawn(overrides, f, std::clamp(drawn, range->lo, range->hi), fleet);
    }
  }
  return out;
}

/// The arena of a random scene: given, from the density, or at the paper's density.
void set_random_arena(Scene& scene, const RandomSceneDef& def) {
  const bool arena_given = def.arena_w > 0.0 || def.arena_h > 0.0;
  if (def.density_per_m2) {
    const double density = *def.density_per_m2;
    if (!(std::isfinite(density) && density > 0.0)) {
      throw SceneError(scene.name, "density",
                       number_text(density) + " robots/m^2: must be a positive number");
    }
    if (arena_given) {
      throw SceneError(scene.name, "density",
                       "give the density or the arena size, not both (the density sets the "
                       "arena)");
    }
    const double side = std::sqrt(static_cast<double>(def.robots) / density);
    scene.arena_w = scene.arena_h = round_to_cm(side);
  } else if (!arena_given) {
    const double side =
        kPaperArenaSideM * std::sqrt(static_cast<double>(def.robots) / kPaperRobots);
    scene.arena_w = scene.arena_h = round_to_cm(side);
  } else {
    scene.arena_w = def.arena_w;
    scene.arena_h = def.arena_h;
  }
  for (const double side : {scene.arena_w, scene.arena_h}) {
    if (!(side > 0.0 && side <= kMaxArenaSideM)) {
      throw SceneError(scene.name + ": arena: side " + number_text(side) + " m is out of range " +
                       arena_side_allowed());
    }
  }
}

}  // namespace

Scene random_scene(const RandomSceneDef& def, const Params& params) {
  Scene scene;
  scene.name = "random-s" + std::to_string(def.seed) + "-n" + std::to_string(def.robots);
  check_count(def.robots, scene.name);
  check_params_or_throw(params, scene.name);
  set_random_arena(scene, def);
  const std::vector<RobotModelOverrides> overrides = draw_models(def, params, scene);
  std::vector<double> radii;
  radii.reserve(overrides.size());
  const double default_radius_m = default_robot_model(params).radius_m;
  for (const RobotModelOverrides& o : overrides)
    radii.push_back(o.radius_m.value_or(default_radius_m));
  // The smallest robots the definition allows (not those one seed happened to draw), so that
  // whether a spacing is accepted does not depend on the seed.
  const double smallest_radius_m = def.radius_range_m ? def.radius_range_m->lo : default_radius_m;
  const double largest_radius_m = *std::max_element(radii.begin(), radii.end());
  const double lo = 2.0 * largest_radius_m;
  if (scene.arena_w - lo < lo || scene.arena_h - lo < lo) {
    throw SceneError(scene.name + ": arena: " + number_text(scene.arena_w) + " x " +
                     number_text(scene.arena_h) +
                     " m leaves no room 2 * radius_m = " + number_text(lo) + " m from the walls");
  }

  const ClearanceMargins margins = clearance_margins(params);
  Spacing start_spacing{params.d_min_m, false, margins};
  Spacing goal_spacing{0.0, true, margins};
  if (def.spacing_m) {
    const double spacing = *def.spacing_m;
    const double contact = 2.0 * smallest_radius_m;
    if (!std::isfinite(spacing) || spacing > kMaxArenaSideM) {
      throw SceneError(scene.name, "spacing", number_text(spacing) + " m: not a finite distance");
    }
    if (!(spacing >= contact)) {
      throw SceneError(scene.name, "spacing",
                       number_text(spacing) +
                           " m is less than 2 * radius_m = " + number_text(contact) + " m" +
                           (def.radius_range_m ? " of the smallest robots" : "") +
                           ": robots that close would overlap");
    }
    // Pairs of larger robots keep at least r_i + r_j (Spacing::pair_m).
    start_spacing = goal_spacing = Spacing{spacing, false, margins};
  }

  Rng rng(def.seed);
  const std::vector<Vec2> starts = place_points(rng, radii, start_spacing, "start", scene);
  const std::vector<Vec2> goals = place_points(rng, radii, goal_spacing, "goal", scene);

  scene.robots.resize(static_cast<std::size_t>(def.robots));
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    RobotSpec& r = scene.robots[i];
    r.id = static_cast<int>(i) + 1;
    r.start = starts[i];
    r.goal = goals[i];
    r.heading_deg = round_heading_deg(rng.uniform(-180.0, 180.0));
    r.speed = def.speed;
    r.model = overrides[i];
  }
  // The construction should already guarantee this; checking is O(n) and catches a bad def.speed.
  validate_scene(scene, params, scene.name);
  return scene;
}

Scene circle_scene(int robots, double circle_radius_m, const Params& params, double arena_side_m) {
  Scene scene;
  scene.name = "circle-" + std::to_string(robots);
  check_count(robots, scene.name);
  check_params_or_throw(params, scene.name);
  const int n = robots;
  double radius = circle_radius_m;
  if (!(radius > 0.0)) radius = circle_radius_for(n, kCrowdSpacingPerDMin * params.d_min_m);
  double side = arena_side_m;
  if (!(side > 0.0)) {
    side = std::ceil(2.0 *
                     (radius + 2.0 * default_robot_model(params).radius_m + kCrowdWallClearanceM) *
                     100.0) /
           100.0;
  }
  scene.arena_w = scene.arena_h = side;
  const Vec2 centre(side / 2.0, side / 2.0);
  scene.robots.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double angle_deg = 360.0 * k / n;
    const Vec2 offset = radius * unit_vector(deg_to_rad(angle_deg));
    RobotSpec& r = scene.robots[static_cast<std::size_t>(k)];
    r.id = k + 1;
    // Rounding the offset, not the points, keeps start and goal exactly antipodal even when the
    // centre lies on a rounding tie (19.95 / 2 = 9.975); the millimetre rounding then only removes
    // floating-point noise from the sums.
    const Vec2 rounded(round_to_cm(offset.x()), round_to_cm(offset.y()));
    r.start = Vec2(round_to_mm(centre.x() + rounded.x()), round_to_mm(centre.y() + rounded.y()));
    r.goal = Vec2(round_to_mm(centre.x() - rounded.x()), round_to_mm(centre.y() - rounded.y()));
    r.heading_deg = round_heading_deg(angle_deg + 180.0);
  }
  validate_scene(scene, params, scene.name);
  return scene;
}

}  // namespace multinav
