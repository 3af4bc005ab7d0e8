// The classic crowd benchmarks (issue 25): two rows swapping sides, two crossing flows and the
// antipodal square, next to the antipodal circle (random_scene.cpp). One library of scenes for
// tests, benchmarks and samples; `multinav scene swap|flows|antipodal` only calls these.
//
// The layouts are computed in whole centimetres: every start and goal lies exactly on the
// centimetre grid that files show, so the distances checked here are the distances of the file.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scenes/foundation/json_input.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using Cm = std::int64_t;

/// The smallest whole number of centimetres not below `m` metres (tolerating the floating-point
/// noise of values such as 3.52 * 100).
Cm cm_up(double m) {
  return static_cast<Cm>(std::ceil(m * 100.0 - 1e-6));
}

Cm even_up(Cm v) {
  return v + (v & 1);
}

double metres(Cm v) {
  return static_cast<double>(v) / 100.0;
}

/// A start or goal in centimetres.
struct PointCm {
  Cm x = 0, y = 0;
};

Vec2 to_vec(const PointCm& p) {
  return Vec2(metres(p.x), metres(p.y));
}

double heading_deg_of(const PointCm& from, const PointCm& to) {
  const double deg = rad_to_deg(
      std::atan2(static_cast<double>(to.y - from.y), static_cast<double>(to.x - from.x)));
  const double h = std::round(deg * 10.0) / 10.0;
  return (h >= 180.0 ? h - 360.0 : h) + 0.0;  // files never show "-0.0"
}

/// What every crowd layout needs: the name, the checked robot count and spacing, and the
/// margin between the formation and the walls.
struct Layout {
  std::string name;
  int n = 0;
  /// The spacing [cm], rounded up to the centimetre.
  Cm spacing = 0;
  /// Between the formation and each wall [cm]: 2 radii + 1 m, as for the circle.
  Cm wall_margin = 0;
};

Layout layout(const char* kind, const CrowdSceneDef& def, const Params& params) {
  Layout out;
  out.name = std::string(kind) + "-" + std::to_string(def.robots);
  out.n = def.robots;
  if (def.robots < 2 || static_cast<std::size_t>(def.robots) > kMaxRobots) {
    throw SceneError(
        out.name, "robots",
        std::to_string(def.robots) + " is out of range [2, " + std::to_string(kMaxRobots) + "]");
  }
  if (const std::string problem = check_params(params); !problem.empty()) {
    throw SceneError(out.name, "params", problem);
  }
  const double radius_m = default_robot_model(params).radius_m;
  const double spacing_m = crowd_spacing_m(def, params);
  if (!(std::isfinite(spacing_m) && spacing_m <= kMaxArenaSideM)) {
    throw SceneError(out.name, "spacing", number_text(spacing_m) + " m: not a finite distance");
  }
  if (!(spacing_m >= 2.0 * radius_m)) {
    throw SceneError(out.name, "spacing",
                     number_text(spacing_m) + " m is less than 2 * radius_m = " +
                         number_text(2.0 * radius_m) + " m: robots that close would overlap");
  }
  out.spacing = cm_up(spacing_m);
  out.wall_margin = cm_up(2.0 * radius_m + kCrowdWallClearanceM);
  return out;
}

/// The scene of a layout: a square arena of `side` cm and the robots' starts and goals, each
/// heading for its goal; validated like a file.
Scene make_scene(const Layout& l, Cm side, const std::vector<PointCm>& starts,
                 const std::vector<PointCm>& goals, const Params& params) {
  Scene scene;
  scene.name = l.name;
  scene.arena_w = scene.arena_h = metres(side);
  scene.robots.resize(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    RobotSpec& r = scene.robots[i];
    r.id = static_cast<int>(i) + 1;
    r.start = to_vec(starts[i]);
    r.goal = to_vec(goals[i]);
    r.heading_deg = heading_deg_of(starts[i], goals[i]);
  }
  validate_scene(scene, params, scene.name);
  return scene;
}

}  // namespace

double crowd_spacing_m(const CrowdSceneDef& def, const Params& params) {
  return def.spacing_m.value_or(kCrowdSpacingPerDMin * params.d_min_m);
}

Scene swap_scene(const CrowdSceneDef& def, const Params& params) {
  const Layout l = layout("swap", def, params);
  // Left row: robots 1..ceil(N/2), right row: the others, slot k of each row at the same height.
  const int left = (l.n + 1) / 2;
  const Cm row_length = static_cast<Cm>(left - 1) * l.spacing;
  const Cm rows_apart = even_up(std::max(row_length, cm_up(kSwapMinRowsApartM)));
  const Cm side = even_up(rows_apart + 2 * l.wall_margin);
  const Cm centre = side / 2;
  const Cm x_left = centre - rows_apart / 2;
  const Cm x_right = centre + rows_apart / 2;
  const Cm y0 = centre - row_length / 2;
  std::vector<PointCm> starts, goals;
  for (int i = 0; i < l.n; ++i) {
    const bool on_left = i < left;
    const Cm y = y0 + static_cast<Cm>(on_left ? i : i - left) * l.spacing;
    starts.push_back({on_left ? x_left : x_right, y});
    goals.push_back({on_left ? x_right : x_left, y});
  }
  return make_scene(l, side, starts, goals, params);
}

Scene flows_scene(const CrowdSceneDef& def, const Params& params) {
  const Layout l = layout("flows", def, params);
  // Stream A (robots 1..ceil(N/2)) is a block of `ranks` side by side and `files` deep that
  // crosses the centre along +x; stream B is its mirror image in the diagonal, along +y.
  const int stream = (l.n + 1) / 2;
  const int ranks = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(stream))));
  const int files = (stream + ranks - 1) / ranks;
  const Cm depth = static_cast<Cm>(files - 1) * l.spacing;
  const Cm width = static_cast<Cm>(ranks - 1) * l.spacing;
  const Cm half_depth = (depth + 1) / 2;  // rounded up: the block reaches this far from its centre
  const Cm half_width = (width + 1) / 2;
  // The two start blocks (left of and below the centre) keep the spacing between them, and so do
  // the two goal blocks: each robot travels 2 (half_depth + half_width + spacing).
  const Cm travel = 2 * (half_depth + half_width + l.spacing);
  const Cm side = even_up(travel + 2 * half_depth + 2 * l.wall_margin);
  const Cm centre = side / 2;
  std::vector<PointCm> offsets;  // of stream A's robots from its block's centre
  for (int k = 0; k < stream; ++k) {
    offsets.push_back({static_cast<Cm>(k / ranks) * l.spacing - depth / 2,
                       static_cast<Cm>(k % ranks) * l.spacing - width / 2});
  }
  std::vector<PointCm> starts, goals;
  for (int i = 0; i < l.n; ++i) {
    const bool in_a = i < stream;
    const PointCm& o = offsets[static_cast<std::size_t>(in_a ? i : i - stream)];
    // Stream A from (centre - travel / 2, centre) to (centre + travel / 2, centre); B mirrored.
    const PointCm from{centre - travel / 2 + o.x, centre + o.y};
    const PointCm to{centre + travel / 2 + o.x, centre + o.y};
    starts.push_back(in_a ? from : PointCm{from.y, from.x});
    goals.push_back(in_a ? to : PointCm{to.y, to.x});
  }
  return make_scene(l, side, starts, goals, params);
}

Scene antipodal_scene(const CrowdSceneDef& def, const Params& params) {
  const Layout l = layout("antipodal", def, params);
  // N robots evenly along the boundary of a square of side L, from its lower-left corner
  // counter-clockwise, `step` apart along the boundary: neighbours are `step` apart in a straight
  // line when the corners are robots (N a multiple of 4), else at least step / sqrt(2) (a corner
  // between two robots). Each goes to the point opposite through the centre.
  const Cm n = l.n;
  const double straight_per_step = n % 4 == 0 ? 1.0 : std::sqrt(0.5);
  Cm step = std::max(cm_up(static_cast<double>(l.spacing) / 100.0 / straight_per_step),
                     cm_up(4.0 * kAntipodalMinSideM / static_cast<double>(n)));
  while ((n * step) % 4 != 0) ++step;  // L = N step / 4 in whole centimetres
  const Cm square = n * step / 4;
  const Cm corner = l.wall_margin;
  const Cm side = square + 2 * l.wall_margin;
  std::vector<PointCm> starts, goals;
  for (Cm k = 0; k < n; ++k) {
    const Cm along = k * step;
    const Cm edge = along / square;
    const Cm t = along % square;
    const PointCm p = edge == 0   ? PointCm{t, 0}
                      : edge == 1 ? PointCm{square, t}
                      : edge == 2 ? PointCm{square - t, square}
                                  : PointCm{0, square - t};
    starts.push_back({corner + p.x, corner + p.y});
    goals.push_back({corner + square - p.x, corner + square - p.y});
  }
  return make_scene(l, side, starts, goals, params);
}

double circle_radius_for(int robots, double spacing_m) {
  double radius = kCircleMinRadiusM;
  if (robots >= 2) radius = std::max(radius, spacing_m / (2.0 * std::sin(kPi / robots)));
  return std::ceil(radius * 100.0) / 100.0;
}

Scene circle_scene(const CrowdSceneDef& def, const Params& params) {
  const Layout l = layout("circle", def, params);
  if (!def.spacing_m) return circle_scene(l.n, 0.0, params);
  // Rounding each offset to the centimetre moves a point by up to 0.005 sqrt(2) m, so a chord
  // may shrink by twice that: the radius is chosen for a chord that much longer.
  constexpr double kRoundingSlackM = 0.015;
  return circle_scene(l.n, circle_radius_for(l.n, metres(l.spacing) + kRoundingSlackM), params);
}

}  // namespace multinav
