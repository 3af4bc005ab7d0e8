// The crowd scenes: swap_scene, flows_scene, antipodal_scene and circle_scene with a spacing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "scene_test_util.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using Generator = std::function<Scene(const CrowdSceneDef&, const Params&)>;

struct Kind {
  const char* name;
  Generator make;
  /// Decimals of the coordinates: whole centimetres, except the circle's millimetres (its
  /// centre may lie on half a centimetre).
  int decimals = 2;
};

std::vector<Kind> kinds() {
  return {
      {"swap", [](const CrowdSceneDef& d, const Params& p) { return swap_scene(d, p); }},
      {"flows", [](const CrowdSceneDef& d, const Params& p) { return flows_scene(d, p); }},
      {"antipodal", [](const CrowdSceneDef& d, const Params& p) { return antipodal_scene(d, p); }},
      {"circle", [](const CrowdSceneDef& d, const Params& p) { return circle_scene(d, p); }, 3}};
}

double min_distance(const std::vector<Vec2>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) best = std::min(best, (points[i] - points[j]).norm());
  }
  return best;
}

bool is_rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale == v;
}

/// The properties every crowd scene has: N robots, ids 1..N, at rest, each heading for its goal,
/// starts and goals pairwise at least `spacing` apart, 2 radii + 1 m from the walls, valid.
void expect_crowd_scene(const Scene& s, int n, double spacing, int decimals, const Params& params) {
  ASSERT_EQ(s.robots.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(s.arena_w, s.arena_h);
  std::vector<Vec2> starts, goals;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    EXPECT_EQ(r.id, static_cast<int>(i) + 1);
    EXPECT_EQ(r.speed, 0.0);
    EXPECT_GT((r.goal - r.start).norm(), 1.0) << "robot " << r.id << " has nowhere to go";
    const double towards_goal = heading_of(r.goal - r.start);
    // Headings are rounded to 0.1 deg, and the circle's points to the centimetre.
    EXPECT_NEAR(wrap_angle(deg_to_rad(r.heading_deg) - towards_goal), 0.0, 2e-3) << r.id;
    for (const Vec2& p : {r.start, r.goal}) {
      EXPECT_TRUE(is_rounded(p.x(), decimals) && is_rounded(p.y(), decimals)) << p.transpose();
      EXPECT_GE(s.arena().wall_distance_m(p), 2.0 * params.radius_m + 1.0 - 0.01) << r.id;
    }
    starts.push_back(r.start);
    goals.push_back(r.goal);
  }
  // Exact in centimetres; the differences of the doubles may miss by an ulp.
  EXPECT_GE(min_distance(starts), spacing - 1e-9);
  EXPECT_GE(min_distance(goals), spacing - 1e-9);
  EXPECT_NO_THROW(validate_scene(s, params, s.name));
  // The file is the scene: written and read back, it loads and validates as it is.
  const Scene loaded = parse_scene(format_scene(s), s.name);
  EXPECT_EQ(format_scene(loaded), format_scene(s));
  EXPECT_NO_THROW(validate_scene(loaded, resolve_params(loaded, Preset::safe, s.name), s.name));
}

TEST(CrowdScenes, EveryKindIsValidFromTwoTo64Robots) {
  const Params params;
  for (const Kind& kind : kinds()) {
    for (int n = 2; n <= 64; ++n) {
      for (const std::optional<double> spacing :
           {std::optional<double>(), std::optional(1.0), std::optional(1.6), std::optional(2.37)}) {
        SCOPED_TRACE(std::string(kind.name) + "-" + std::to_string(n) + " spacing " +
                     (spacing ? std::to_string(*spacing) : "default"));
        CrowdSceneDef def;
        def.robots = n;
        def.spacing_m = spacing;
        const Scene s = kind.make(def, params);
        EXPECT_EQ(s.name, std::string(kind.name) + "-" + std::to_string(n));
        // The circle's default keeps its own rule (chords 1.1 d_min, to the centimetre).
        const double expected = spacing ? *spacing : kCrowdSpacingPerDMin * params.d_min_m;
        expect_crowd_scene(s, n, expected - (spacing ? 0.0 : 0.02), kind.decimals, params);
      }
    }
  }
}

TEST(CrowdScenes, SameDefinitionSameBytes) {
  for (const Kind& kind : kinds()) {
    CrowdSceneDef def;
    def.robots = 24;
    def.spacing_m = 1.8;
    EXPECT_EQ(format_scene(kind.make(def, Params{})), format_scene(kind.make(def, Params{})))
        << kind.name;
  }
}

TEST(CrowdScenes, SwapExchangesTheRows) {
  CrowdSceneDef def;
  def.robots = 12;
  const Scene s = swap_scene(def, Params{});
  // 6 per row, 3.52 m apart (1.1 d_min): rows 17.6 m apart, 2 m to the walls.
  EXPECT_EQ(s.arena_w, 21.6);
  for (int k = 0; k < 6; ++k) {
    const RobotSpec& left = s.robots[static_cast<std::size_t>(k)];
    const RobotSpec& right = s.robots[static_cast<std::size_t>(k + 6)];
    EXPECT_EQ(left.start.x(), 2.0);
    EXPECT_EQ(right.start.x(), 19.6);
    EXPECT_EQ(left.goal, right.start);
    EXPECT_EQ(right.goal, left.start);
    EXPECT_EQ(left.heading_deg, 0.0);
    EXPECT_EQ(right.heading_deg, -180.0);  // headings in [-180, 180), as in every generated scene
    EXPECT_NEAR(left.start.y(), 2.0 + 3.52 * k, 1e-9);
  }
  // Two robots: the rows are kSwapMinRowsApartM apart.
  def.robots = 2;
  const Scene two = swap_scene(def, Params{});
  EXPECT_NEAR((two.robots[0].goal - two.robots[0].start).norm(), kSwapMinRowsApartM, 1e-9);
  // An odd count: the left row has one more robot, and it takes the right row's free slot.
  def.robots = 5;
  const Scene odd = swap_scene(def, Params{});
  EXPECT_EQ(odd.robots[2].goal.y(), odd.robots[2].start.y());
  EXPECT_GT(odd.robots[2].goal.x(), odd.robots[2].start.x());
}

TEST(CrowdScenes, FlowsCrossAtTheCentre) {
  CrowdSceneDef def;
  def.robots = 10;
  const Scene s = flows_scene(def, Params{});
  const Vec2 centre(s.arena_w / 2, s.arena_h / 2);
  double travel = -1.0;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    const Vec2 d = r.goal - r.start;
    if (travel < 0) travel = d.norm();
    EXPECT_NEAR(d.norm(), travel, 1e-9) << "every robot travels as far";
    if (i < 5) {  // stream A along +x
      EXPECT_EQ(d.y(), 0.0);
      EXPECT_GT(d.x(), 0.0);
      EXPECT_LT(r.start.x(), centre.x());
      EXPECT_GT(r.goal.x(), centre.x());
      // Its mirror image in the diagonal is robot i + 5's start (stream B along +y).
      if (i + 5 < s.robots.size()) {
        const RobotSpec& b = s.robots[i + 5];
        EXPECT_NEAR(b.start.x() - centre.x(), r.start.y() - centre.y(), 1e-9);
        EXPECT_NEAR(b.start.y() - centre.y(), r.start.x() - centre.x(), 1e-9);
        EXPECT_EQ(b.heading_deg, 90.0);
      }
    }
  }
  // The streams' paths cross: the lines y = const of A and x = const of B meet inside both.
  EXPECT_LT(s.robots[0].start.x(), s.robots[5].start.x());
  EXPECT_GT(s.robots[0].goal.x(), s.robots[5].start.x());
}

TEST(CrowdScenes, AntipodalSquareOfEight) {
  CrowdSceneDef def;
  def.robots = 8;
  const Scene s = antipodal_scene(def, Params{});
  // Corners and edge midpoints of a 14 m square (kAntipodalMinSideM), 2 m from the walls.
  EXPECT_EQ(s.arena_w, 18.0);
  const std::vector<Vec2> expected{{2, 2},   {9, 2},  {16, 2}, {16, 9},
                                   {16, 16}, {9, 16}, {2, 16}, {2, 9}};
  const Vec2 centre(9.0, 9.0);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(s.robots[k].start, expected[k]) << k;
    EXPECT_EQ(s.robots[k].goal, expected[(k + 4) % 8]) << k;
    EXPECT_EQ(s.robots[k].start + s.robots[k].goal, 2.0 * centre);
  }
  // Many robots: the square grows so that neighbours keep the spacing.
  def.robots = 48;
  def.spacing_m = 1.6;
  const Scene big = antipodal_scene(def, Params{});
  EXPECT_NEAR(big.arena_w, 48 * 1.6 / 4 + 4.0, 1e-9);
}

TEST(CrowdScenes, CircleWithASpacing) {
  CrowdSceneDef def;
  def.robots = 48;
  const std::string plain = format_scene(circle_scene(48, 0.0, Params{}));
  EXPECT_EQ(format_scene(circle_scene(def, Params{})), plain) << "the default is the old circle";
  def.spacing_m = 1.6;
  const Scene s = circle_scene(def, Params{});
  const Vec2 centre(s.arena_w / 2, s.arena_h / 2);
  const double radius = (s.robots[0].start - centre).norm();
  EXPECT_LT(radius, (circle_scene(48, 0.0, Params{}).robots[0].start -
                     Vec2(circle_scene(48, 0.0, Params{}).arena_w / 2,
                          circle_scene(48, 0.0, Params{}).arena_w / 2))
                        .norm());
  EXPECT_NEAR(2 * radius * std::sin(kPi / 48), 1.6, 0.03);
}

TEST(CrowdScenes, BadDefinitionsNameTheField) {
  for (const Kind& kind : kinds()) {
    SCOPED_TRACE(kind.name);
    CrowdSceneDef def;
    def.robots = 1;
    EXPECT_SCENE_ERROR(kind.make(def, Params{}), "robots", "1", "[2, 200000]");
    def.robots = 8;
    def.spacing_m = 0.9;
    EXPECT_SCENE_ERROR(kind.make(def, Params{}), "-8", "spacing",
                       "0.9 m is less than 2 * radius_m");
    def.spacing_m = std::numeric_limits<double>::infinity();
    EXPECT_SCENE_ERROR(kind.make(def, Params{}), "spacing", "finite");
    def.spacing_m = 5e5;  // the arena would exceed 1e6 m
    EXPECT_SCENE_ERROR(kind.make(def, Params{}), "arena");
  }
}

}  // namespace
}  // namespace multinav
