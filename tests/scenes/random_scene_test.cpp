// random_scene and circle_scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "scene_test_util.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

/// Whether `v` is the double nearest to a decimal with `decimals` digits after the point (what
/// parsing such a decimal from a file gives).
bool is_rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale == v;
}

/// The smallest distance between any two points, by sorting on x and sweeping: independent of the
/// library's hash grid, and fast enough for 10000 points.
double min_pair_distance(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x(); });
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size() && points[j].x() - points[i].x() < best; ++j) {
      best = std::min(best, (points[j] - points[i]).norm());
    }
  }
  return best;
}

/// Asserts every documented property of a random scene made with `params`.
void expect_random_scene_constraints(const Scene& s, const Params& params, double speed = 0.0) {
  const double margin = 2.0 * params.radius_m;
  std::vector<Vec2> starts;
  std::vector<Vec2> goals;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    ASSERT_EQ(r.id, static_cast<int>(i) + 1);
    for (const Vec2& p : {r.start, r.goal}) {
      ASSERT_GE(p.x(), margin);
      ASSERT_LE(p.x(), s.arena_w - margin);
      ASSERT_GE(p.y(), margin);
      ASSERT_LE(p.y(), s.arena_h - margin);
      ASSERT_TRUE(is_rounded(p.x(), 2) && is_rounded(p.y(), 2)) << p.x() << ", " << p.y();
    }
    ASSERT_GE(r.heading_deg, -180.0);
    ASSERT_LT(r.heading_deg, 180.0);
    ASSERT_TRUE(is_rounded(r.heading_deg, 1)) << r.heading_deg;
    ASSERT_EQ(r.speed, speed);
    starts.push_back(r.start);
    goals.push_back(r.goal);
  }
  EXPECT_GE(min_pair_distance(starts), params.d_min_m);
  EXPECT_GE(min_pair_distance(goals), std::max(params.parked_clearance_m, 2.0 * params.radius_m));
  EXPECT_NO_THROW(validate_scene(s, params, s.name));
}

TEST(RandomScene, SameSeedSameSceneOtherSeedOtherScene) {
  const Params params;
  RandomSceneDef def;
  def.seed = 42;
  const std::string a = scene_to_json(random_scene(def, params)).dump();
  const std::string b = scene_to_json(random_scene(def, params)).dump();
  EXPECT_EQ(a, b);
  def.seed = 43;
  const std::string c = scene_to_json(random_scene(def, params)).dump();
  EXPECT_NE(a, c);
}

TEST(RandomScene, NameArenaAndIds) {
  RandomSceneDef def;
  def.seed = 7;
  const Scene s = random_scene(def, Params{});
  EXPECT_EQ(s.name, "random-s7-n8");
  EXPECT_EQ(s.arena_w, 19.95);
  EXPECT_EQ(s.arena_h, 19.95);
  EXPECT_TRUE(s.params.empty());
  ASSERT_EQ(s.robots.size(), 8u);
}

TEST(RandomScene, ConstraintsHoldForEightRobotsOver200Seeds) {
  const Params params;
  double heading_sum = 0.0;
  double x_sum = 0.0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomSceneDef def;
    def.seed = seed;
    const Scene s = random_scene(def, params);
    expect_random_scene_constraints(s, params);
    for (const RobotSpec& r : s.robots) {
      heading_sum += r.heading_deg;
      x_sum += r.start.x() + r.goal.x();
      ++count;
    }
  }
  // Uniform headings average near 0 (sd of the mean ~ 104 / sqrt(1600) = 2.6 deg); uniform
  // positions near the centre.
  EXPECT_NEAR(heading_sum / count, 0.0, 13.0);
  EXPECT_NEAR(x_sum / (2 * count), 19.95 / 2, 0.75);
}

TEST(RandomScene, TenThousandRobotsAtThePaperDensity) {
  const Params params;
  RandomSceneDef def;
  def.robots = 10000;
  def.seed = 3;
  def.arena_w = 0.0;  // paper density
  def.arena_h = 0.0;
  const Scene s = random_scene(def, params);
  EXPECT_EQ(s.arena_w, 705.34);  // 19.95 * sqrt(10000 / 8), to the centimetre
  EXPECT_EQ(s.arena_h, 705.34);
  ASSERT_EQ(s.robots.size(), 10000u);
  expect_random_scene_constraints(s, params);
}

TEST(RandomScene, OtherParamsAndSpeed) {
  Params params;
  params.radius_m = 0.25;
  params.d_min_m = 1.5;
  params.parked_clearance_m = 0.0;  // goals then only need 2 radii
  RandomSceneDef def;
  def.robots = 30;
  def.arena_w = 12.0;
  def.arena_h = 9.0;
  def.speed = 0.2;
  const Scene s = random_scene(def, params);
  EXPECT_EQ(s.arena_w, 12.0);
  EXPECT_EQ(s.arena_h, 9.0);
  expect_random_scene_constraints(s, params, 0.2);
}

TEST(RandomScene, GivesUpWhenTooDense) {
  RandomSceneDef def;
  def.robots = 1000;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "random-s1-n1000", "could not place",
                     "too dense");
}

TEST(RandomScene, RejectsBadDefinitions) {
  RandomSceneDef def;
  def.robots = 0;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "robots", "range");
  def.robots = static_cast<int>(kMaxRobots) + 1;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "robots", "range");
  def = RandomSceneDef{};
  def.speed = 1.0;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "speed", "v_max");
  def = RandomSceneDef{};
  def.arena_w = 1.5;  // less than 4 radii
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "arena", "no room");
  def = RandomSceneDef{};
  def.arena_w = 2e6;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "arena", "range");
  Params bad;
  bad.a_min = 1.0;
  EXPECT_SCENE_ERROR(random_scene(RandomSceneDef{}, bad), "params", "a_min");
}

TEST(CircleScene, AutomaticRadiusAndArena) {
  const Params params;
  const Scene s = circle_scene(8, 0.0, params);
  EXPECT_EQ(s.name, "circle-8");
  // The radius is at least 7 m; 2 radii + 1 m between circle and wall.
  EXPECT_EQ(s.arena_w, 18.0);
  EXPECT_EQ(s.arena_h, 18.0);
  const Vec2 centre(9.0, 9.0);
  ASSERT_EQ(s.robots.size(), 8u);
  for (std::size_t k = 0; k < s.robots.size(); ++k) {
    const RobotSpec& r = s.robots[k];
    EXPECT_EQ(r.id, static_cast<int>(k) + 1);
    EXPECT_NEAR((r.start - centre).norm(), 7.0, 0.01);
    EXPECT_NEAR((r.start + r.goal - 2 * centre).norm(), 0.0, 1e-9);  // antipodal
    const double expected_angle = deg_to_rad(45.0 * static_cast<double>(k));
    EXPECT_NEAR(wrap_angle(heading_of(r.start - centre) - expected_angle), 0.0, 1e-3);
    // Heading at the centre (and so at the goal).
    const double towards_centre = heading_of(centre - r.start);
    EXPECT_NEAR(wrap_angle(deg_to_rad(r.heading_deg) - towards_centre), 0.0, 2e-3);
  }
}

TEST(CircleScene, ManyRobotsKeepNeighboursApart) {
  const Params params;
  const int n = 100;
  const Scene s = circle_scene(n, 0.0, params);
  std::vector<Vec2> starts;
  for (const RobotSpec& r : s.robots) starts.push_back(r.start);
  for (int k = 0; k < n; ++k) {
    const double gap = (starts[k] - starts[(k + 1) % n]).norm();
    EXPECT_GE(gap, params.d_min_m) << k;
    EXPECT_LE(gap, 1.2 * params.d_min_m) << k;  // not needlessly large
  }
  const Vec2 centre(s.arena_w / 2, s.arena_h / 2);
  const double radius = (starts[0] - centre).norm();
  EXPECT_GE(2 * kPi * radius, n * params.d_min_m * 1.1);
  EXPECT_NEAR(s.arena_w, 2 * (radius + 2 * params.radius_m + 1.0), 0.02);
}

TEST(CircleScene, ExplicitRadiusAndArena) {
  const Scene s = circle_scene(6, 5.0, Params{}, 20.0);
  EXPECT_EQ(s.arena_w, 20.0);
  for (const RobotSpec& r : s.robots) EXPECT_NEAR((r.start - Vec2(10, 10)).norm(), 5.0, 0.01);
  EXPECT_SCENE_ERROR(circle_scene(6, 12.0, Params{}, 20.0), "circle-6", "outside");
  EXPECT_SCENE_ERROR(circle_scene(0, 5.0, Params{}), "circle-0", "range");
  EXPECT_NO_THROW(circle_scene(1, 0.0, Params{}));
}

}  // namespace
}  // namespace multinav
