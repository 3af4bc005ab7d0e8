// random_scene and circle_scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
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

// A crowd as issue 25 asks for it: the spacing binds starts and goals alike, far below d_min.
TEST(RandomScene, SpacingKeepsStartsAndGoalsApart) {
  const Params params;
  for (const auto& [robots, spacing] : {std::pair{32, 2.0}, std::pair{64, 1.6}}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      SCOPED_TRACE(std::to_string(robots) + " robots, seed " + std::to_string(seed));
      RandomSceneDef def;
      def.robots = robots;
      def.seed = seed;
      def.spacing_m = spacing;
      const Scene s = random_scene(def, params);
      ASSERT_EQ(s.robots.size(), static_cast<std::size_t>(robots));
      EXPECT_EQ(s.arena_w, 19.95);
      std::vector<Vec2> starts;
      std::vector<Vec2> goals;
      for (const RobotSpec& r : s.robots) {
        starts.push_back(r.start);
        goals.push_back(r.goal);
      }
      const double start_gap = min_pair_distance(starts);
      const double goal_gap = min_pair_distance(goals);
      EXPECT_GE(start_gap, spacing);
      EXPECT_GE(goal_gap, spacing);
      // At this density random placement packs some pairs near the limit: the spacing is what
      // binds, not d_min (3.2) or parked_clearance_m (2.0).
      EXPECT_LT(start_gap, params.d_min_m);
      if (spacing < params.parked_clearance_m) {
        EXPECT_LT(goal_gap, params.parked_clearance_m);
      }
      EXPECT_NO_THROW(validate_scene(s, params, s.name));
    }
  }
}

TEST(RandomScene, SpacingIsDeterministicAndChangesTheScene) {
  RandomSceneDef def;
  def.robots = 32;
  def.seed = 9;
  def.spacing_m = 2.0;
  const std::string a = scene_to_json(random_scene(def, Params{})).dump();
  EXPECT_EQ(a, scene_to_json(random_scene(def, Params{})).dump());
  def.spacing_m.reset();
  def.arena_w = def.arena_h = 40.0;  // room for the default rule
  EXPECT_NE(a, scene_to_json(random_scene(def, Params{})).dump());
}

TEST(RandomScene, SpacingBelowTwoRadiiIsRefused) {
  RandomSceneDef def;
  def.spacing_m = 0.99;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "random-s1-n8", "spacing", "0.99",
                     "2 * radius_m = 1.0", "overlap");
  def.spacing_m = 1.0;  // touching is allowed, as in scene files
  EXPECT_NO_THROW(random_scene(def, Params{}));
  def.spacing_m = 0.0;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "spacing");
  def.spacing_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "spacing", "finite");
  Params small;
  small.radius_m = 0.25;
  def.spacing_m = 0.6;
  EXPECT_NO_THROW(random_scene(def, small));
}

TEST(RandomScene, DensitySetsASquareArena) {
  RandomSceneDef def;
  def.robots = 64;
  def.arena_w = def.arena_h = 0.0;
  def.density_per_m2 = 0.16;
  def.spacing_m = 1.6;
  const Scene s = random_scene(def, Params{});
  EXPECT_EQ(s.arena_w, 20.0);  // sqrt(64 / 0.16)
  EXPECT_EQ(s.arena_h, 20.0);
  EXPECT_EQ(s.robots.size(), 64u);
  def.robots = 10;
  def.density_per_m2 = 0.03;
  EXPECT_EQ(random_scene(def, Params{}).arena_w, 18.26);  // sqrt(333.3...) to the centimetre
}

TEST(RandomScene, BadDensityIsRefused) {
  RandomSceneDef def;
  def.density_per_m2 = 0.1;  // the default arena is 19.95 m: both given
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "density", "not both");
  def.arena_w = def.arena_h = 0.0;
  def.density_per_m2 = -1.0;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "density", "positive");
  def.density_per_m2 = 0.0;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "density", "positive");
  def.density_per_m2 = 1e-12;  // a side of 2.8e6 m
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "arena", "range");
}

TEST(RandomScene, TooDenseNamesWhatDoesNotFit) {
  RandomSceneDef def;
  def.robots = 200;
  def.arena_w = def.arena_h = 0.0;
  def.density_per_m2 = 0.3;
  def.spacing_m = 1.6;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "random-s1-n200", "could not place the start",
                     "200 starts at least 1.6 m apart", "25.82 x 25.82 m arena", "too dense");
  def.robots = 1000;
  def.density_per_m2.reset();
  def.spacing_m.reset();
  def.arena_w = def.arena_h = 19.95;
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "3.2 m apart");
}

/// Issue 23's mixed fleet: radius 0.3-0.8 m, v_max 0.2-0.5 m/s, a_max 0.03-0.08 m/s^2.
RandomSceneDef mixed_fleet(int robots, std::uint64_t seed) {
  RandomSceneDef def;
  def.robots = robots;
  def.seed = seed;
  def.arena_w = def.arena_h = 0.0;
  def.radius_range_m = ValueRange{0.3, 0.8};
  def.speed_range = ValueRange{0.2, 0.5};
  def.accel_range = ValueRange{0.03, 0.08};
  return def;
}

/// Asserts the geometry of a (mixed) random scene against each robot's own radius: walls 2 r_i
/// away, starts and goals pairwise at least `pair(r_i, r_j)` apart (all pairs: small scenes).
using PairDistance = std::function<double(double, double)>;

void expect_mixed_geometry(const Scene& s, const Params& params, const PairDistance& start_pair,
                           const PairDistance& goal_pair) {
  const std::vector<RobotModel> models = robot_models(s, params, s.name);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& a = s.robots[i];
    const double r_i = models[i].radius_m;
    for (const Vec2& p : {a.start, a.goal}) {
      ASSERT_GE(s.arena().wall_distance_m(p), 2.0 * r_i) << "robot " << a.id;
    }
    for (std::size_t j = 0; j < i; ++j) {
      const RobotSpec& b = s.robots[j];
      const double r_j = models[j].radius_m;
      ASSERT_GE((a.start - b.start).norm(), start_pair(r_i, r_j)) << a.id << ", " << b.id;
      ASSERT_GE((a.goal - b.goal).norm(), goal_pair(r_i, r_j)) << a.id << ", " << b.id;
    }
  }
}

TEST(RandomScene, MixedFleetDrawsEachRobotsModelWithinTheRanges) {
  const Params params;
  std::vector<double> radii, speeds, accels;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Scene s = random_scene(mixed_fleet(10, seed), params);
    EXPECT_EQ(s.arena_w, 22.3);  // the paper's density for 10 robots
    const std::vector<RobotModel> models = robot_models(s, params, s.name);
    for (std::size_t i = 0; i < models.size(); ++i) {
      const RobotModel& m = models[i];
      const RobotModelOverrides& o = s.robots[i].model;
      EXPECT_GE(m.radius_m, 0.3);
      EXPECT_LE(m.radius_m, 0.8);
      EXPECT_GE(m.v_max, 0.2);
      EXPECT_LE(m.v_max, 0.5);
      EXPECT_GE(m.a_max, 0.03);
      EXPECT_LE(m.a_max, 0.08);
      EXPECT_TRUE(is_rounded(m.radius_m, 3) && is_rounded(m.v_max, 3) && is_rounded(m.a_max, 4));
      // a_min and b_max keep the fleet's default; a key only where the value differs from it.
      EXPECT_EQ(m.a_min, params.a_min);
      EXPECT_EQ(m.b_max, params.b_max);
      EXPECT_FALSE(o.a_min || o.b_max);
      EXPECT_EQ(o.radius_m.has_value(), m.radius_m != params.radius_m);
      EXPECT_EQ(o.v_max.has_value(), m.v_max != params.v_max);
      radii.push_back(m.radius_m);
      speeds.push_back(m.v_max);
      accels.push_back(m.a_max);
    }
  }
  // Uniform: the means near the middle of each range (500 draws: sd of the mean ~ 0.0065 m for
  // the radius), and both halves of each range drawn.
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  EXPECT_NEAR(mean(radii), 0.55, 0.03);
  EXPECT_NEAR(mean(speeds), 0.35, 0.02);
  EXPECT_NEAR(mean(accels), 0.055, 0.003);
  EXPECT_LT(*std::min_element(radii.begin(), radii.end()), 0.35);
  EXPECT_GT(*std::max_element(radii.begin(), radii.end()), 0.75);
}

TEST(RandomScene, MixedFleetPlacesEachRobotWithItsOwnRadius) {
  const Params params;
  const ClearanceMargins margins = clearance_margins(params);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scene s = random_scene(mixed_fleet(10, seed), params);
    expect_mixed_geometry(
        s, params, [&](double, double) { return params.d_min_m; },
        [&](double r_i, double r_j) { return std::max(r_i + r_j, margins.parked(r_i, r_j)); });
  }
  // With a spacing: at least the spacing, and r_i + r_j for pairs of larger robots.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    RandomSceneDef def = mixed_fleet(40, seed);
    def.arena_w = def.arena_h = 19.95;
    def.spacing_m = 1.0;
    const Scene s = random_scene(def, params);
    const auto pair = [](double r_i, double r_j) { return std::max(1.0, r_i + r_j); };
    expect_mixed_geometry(s, params, pair, pair);
  }
}

TEST(RandomScene, SpeedAndAccelRangesLeaveTheGeometryAlone) {
  RandomSceneDef def;
  def.robots = 12;
  def.seed = 4;
  const Scene plain = random_scene(def, Params{});
  def.speed_range = ValueRange{0.2, 0.5};
  def.accel_range = ValueRange{0.03, 0.08};
  const Scene mixed = random_scene(def, Params{});
  for (std::size_t i = 0; i < plain.robots.size(); ++i) {
    EXPECT_EQ(plain.robots[i].start, mixed.robots[i].start);
    EXPECT_EQ(plain.robots[i].goal, mixed.robots[i].goal);
    EXPECT_EQ(plain.robots[i].heading_deg, mixed.robots[i].heading_deg);
  }
  // The same seed gives the same fleet.
  EXPECT_EQ(format_scene(mixed), format_scene(random_scene(def, Params{})));
}

TEST(RandomScene, SmallAccelerationsLowerAMin) {
  RandomSceneDef def;
  def.robots = 20;
  def.accel_range = ValueRange{0.002, 0.004};  // below the default a_min 0.005
  const Scene s = random_scene(def, Params{});
  for (const RobotSpec& r : s.robots) {
    ASSERT_TRUE(r.model.a_max && r.model.a_min);
    EXPECT_EQ(*r.model.a_min, *r.model.a_max);
  }
  EXPECT_NO_THROW(validate_scene(s, Params{}, s.name));
}

TEST(RandomScene, AllDefaultValuesWriteNoKeys) {
  RandomSceneDef def;
  def.radius_range_m = ValueRange{0.5, 0.5};
  def.speed_range = ValueRange{0.3, 0.3};
  const Scene s = random_scene(def, Params{});
  for (const RobotSpec& r : s.robots) EXPECT_EQ(r.model, RobotModelOverrides{});
  EXPECT_EQ(format_scene(s), format_scene(random_scene(RandomSceneDef{}, Params{})));
}

TEST(RandomScene, BadRangesNameTheOption) {
  RandomSceneDef def;
  def.radius_range_m = ValueRange{0.8, 0.3};
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "radius-range", "[0.8, 0.3] is empty");
  def.radius_range_m = ValueRange{0.3, 1.7};  // d_min_m 3.2 must exceed 2 radius_m
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "radius-range", "1.7", "d_min_m");
  def.radius_range_m = ValueRange{0.0, 0.5};
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "radius-range", "radius_m", "range");
  def = RandomSceneDef{};
  def.speed_range = ValueRange{0.05, 0.3};  // below approach_min_speed 0.1
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "speed-range", "0.05", "approach_min_speed");
  def = RandomSceneDef{};
  def.accel_range = ValueRange{0.03, 20.0};
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "accel-range", "20", "a_max");
  def = RandomSceneDef{};
  def.spacing_m = 0.5;
  def.radius_range_m = ValueRange{0.3, 0.8};
  EXPECT_SCENE_ERROR(random_scene(def, Params{}), "spacing", "0.6 m of the smallest robots");
}

// Issue 23 counted 37 of 60 mixed scenes made by hand as invalid; every generated one must load.
TEST(RandomScene, EveryGeneratedMixedSceneLoadsAndValidates) {
  const Params params;
  int scenes = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    for (RandomSceneDef def :
         {mixed_fleet(10, seed), mixed_fleet(16, seed), mixed_fleet(32, seed)}) {
      if (def.robots == 32) {
        def.arena_w = def.arena_h = 19.95;
        def.spacing_m = 1.6;
        def.speed = 0.2;  // within every drawn v_max
      }
      SCOPED_TRACE(std::to_string(def.robots) + " robots, seed " + std::to_string(seed));
      const Scene s = random_scene(def, params);
      const Scene loaded = parse_scene(format_scene(s), s.name);
      ASSERT_NO_THROW(validate_scene(loaded, resolve_params(loaded, Preset::safe, s.name), s.name));
      ASSERT_EQ(format_scene(loaded), format_scene(s));
      ++scenes;
    }
  }
  EXPECT_EQ(scenes, 900);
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
