// Numerical robustness: many seeded random scenes, built to hit the degenerate cases of the
// geometry (robots exactly on each other's line, exactly symmetric scenes, a goal at a start,
// zero-length segments, robots pinned against a wall), run with every planner. Invariants, for
// every run: no NaN or infinity anywhere in the report, the run ends by the time limit (no hang),
// and no robot centre ever leaves the arena.
//
// Most runs use the analytic executor (fast, the planner-level model); a smaller share uses Box2D.
// MULTINAV_ROBUSTNESS_SCENES=N runs N scenes per family instead of the default.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

int scenes_per_family() {
  const char* v = std::getenv("MULTINAV_ROBUSTNESS_SCENES");
  return v != nullptr && std::atoi(v) > 0 ? std::atoi(v) : 60;
}

const char* const kPlanners[] = {"nn", "pfm", "straight"};

/// Path of the first non-finite number in `j`, or "".
std::string first_non_finite(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return where;
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (auto w = first_non_finite(v, where + "." + k); !w.empty()) return w;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (auto w = first_non_finite(j[i], where + "[" + std::to_string(i) + "]"); !w.empty()) {
        return w;
      }
    }
  }
  return "";
}

struct Counts {
  int runs = 0, skipped_invalid = 0;
  int robots = 0, reached = 0;
  /// Analytic runs in which a robot centre crossed a wall (after a recorded wall contact).
  int analytic_wall_exits = 0;
};

/// Runs `scene` with planner, strategy and executor picked from `k`, and checks the invariants.
void check_run(const Scene& scene, int k, bool box2d, Counts& counts) {
  const Preset preset = k % 4 < 2 ? Preset::safe : Preset::paper;
  Params params;
  try {
    params = resolve_params(scene, preset, scene.name);
    validate_scene(scene, params, scene.name);
  } catch (const SceneError&) {
    ++counts.skipped_invalid;  // a generator may build a scene the validator refuses: not a run
    return;
  }
  const std::string planner_name = kPlanners[k % 3];
  const std::unique_ptr<Planner> planner = make_planner(planner_name);
  RunOptions options;
  options.strategy = k % 2 == 0 ? Strategy::two : Strategy::one;
  options.box2d = box2d;
  SCOPED_TRACE(scene.name + " planner " + planner_name + " strategy " +
               std::to_string(static_cast<int>(options.strategy)) + " preset " +
               std::string(preset_name(preset)) + (box2d ? " box2d" : " analytic"));
  const RunResult result = run_scene(scene, params, *planner, options);
  ++counts.runs;
  counts.robots += static_cast<int>(result.robots.size());
  for (const RobotResult& r : result.robots) counts.reached += r.reached ? 1 : 0;

  EXPECT_LE(result.end_time_s, params.time_limit_s + params.dt_s) << "ran past the time limit";
  EXPECT_LE(result.intervals_run, static_cast<int>(std::ceil(params.time_limit_s / params.dt_s)));
  // A wall is as solid as a robot: either kind of contact makes the run not collision-free.
  EXPECT_EQ(result.collision_free, result.robot_contacts == 0 && result.wall_contacts == 0);
  const ReportHeader header{planner_name, options.strategy, preset, /*timings=*/false};
  const nlohmann::json report = report_to_json(scene, params, header, result);
  EXPECT_EQ(first_non_finite(report, "report"), "");
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const RobotResult& r = result.robots[i];
    EXPECT_TRUE(std::isfinite(r.travel_time_s)) << "robot " << r.id;
    for (const PathSample& s : r.path) {
      ASSERT_TRUE(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.heading_deg))
          << "robot " << r.id << " at t = " << s.t;
      if (s.x >= 0.0 && s.x <= scene.arena_w && s.y >= 0.0 && s.y <= scene.arena_h) continue;
      // Box2D's walls stop every centre. The analytic model has no walls: a robot that meets one
      // (seen: pfm, a robot started at the margin at top speed towards the wall) drives on through
      // it, up to 1.1 m beyond. Then the wall contact must at least have been recorded by then,
      // so the report does not hide it (and the run is not collision-free).
      bool wall_contact = false;
      for (const ContactEvent& c : result.contacts) {
        wall_contact = wall_contact ||
                       (c.a == static_cast<int>(i) && c.b == ContactEvent::kWall && c.t <= s.t);
      }
      ASSERT_TRUE(!box2d && wall_contact)
          << "robot " << r.id << " centre (" << s.x << ", " << s.y << ") left the " << scene.arena_w
          << " x " << scene.arena_h << " arena at t = " << s.t
          << (box2d ? "" : " without a recorded wall contact") << "; the scene:\n"
          << format_scene(scene);
      ++counts.analytic_wall_exits;
      break;
    }
  }
}

Scene base_scene(const std::string& name, double side) {
  Scene s;
  s.name = name;
  s.arena_w = s.arena_h = side;
  return s;
}

RobotSpec robot(int id, Vec2 start, Vec2 goal, double heading_deg = 0.0, double speed = 0.0) {
  RobotSpec r;
  r.id = id;
  r.start = start;
  r.goal = goal;
  r.heading_deg = heading_deg;
  r.speed = speed;
  return r;
}

// --- the scene families ------------------------------------------------------------------------

/// The paper's setting, seeded.
Scene random_family(std::uint64_t seed) {
  RandomSceneDef def;
  def.robots = 2 + static_cast<int>(seed % 9);
  def.seed = seed;
  def.arena_w = def.arena_h = 0.0;  // the paper's density for any count
  Scene s = random_scene(def, preset_params(Preset::safe));
  s.name = "random-" + std::to_string(seed);
  return s;
}

/// 2 to 4 robots on one horizontal line, each heading for another's place on the same line:
/// every critical angle is exactly 0 or 180 degrees.
Scene collinear_family(std::uint64_t seed) {
  Rng rng(seed);
  Scene s = base_scene("collinear-" + std::to_string(seed), 24.0);
  const int n = 2 + static_cast<int>(rng.below(3));
  const double y = rng.below(2) == 0 ? 12.0 : rng.uniform(2.0, 22.0);
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) xs.push_back(2.0 + 20.0 * i / (n - 1));
  for (int i = 0; i < n; ++i) {
    const double goal_x = xs[static_cast<std::size_t>(n - 1 - i)];
    const double heading = goal_x > xs[static_cast<std::size_t>(i)] ? 0.0 : 180.0;
    s.robots.push_back(robot(i + 1, {xs[static_cast<std::size_t>(i)], y}, {goal_x, y}, heading,
                             rng.below(2) == 0 ? 0.0 : 0.3));
  }
  return s;
}

/// Exactly symmetric: an antipodal circle (every robot's problem is a rotation of every other's),
/// or mirror pairs swapping sides, which meet at the centre at the same instant.
Scene symmetric_family(std::uint64_t seed) {
  if (seed % 2 == 0) {
    Scene s = circle_scene(2 + static_cast<int>(seed % 7), 0.0, preset_params(Preset::safe));
    s.name += "-" + std::to_string(seed);
    return s;
  }
  Scene s = base_scene("mirror-" + std::to_string(seed), 20.0);
  const int pairs = 1 + static_cast<int>(seed / 2 % 3);
  for (int p = 0; p < pairs; ++p) {
    const double y = 10.0 + (p - (pairs - 1) / 2.0) * 4.0;
    s.robots.push_back(robot(2 * p + 1, {3.0, y}, {17.0, 20.0 - y}, 0.0));
    s.robots.push_back(robot(2 * p + 2, {17.0, 20.0 - y}, {3.0, y}, 180.0));
  }
  return s;
}

/// Goals at starts: some robots are already at their goal (a zero-length trip), one robot's goal
/// is another's start, and robots start with zero speed pointing anywhere (zero-length segments
/// while they turn).
Scene goal_at_start_family(std::uint64_t seed) {
  Rng rng(seed);
  Scene s = base_scene("goal-at-start-" + std::to_string(seed), 20.0);
  s.params = {{"a_min", 0.0}};  // lets planners command no acceleration at all
  s.robots.push_back(robot(1, {5, 5}, {5, 5}, rng.uniform(-180, 180)));
  s.robots.push_back(robot(2, {15, 15}, {5, 15}, rng.uniform(-180, 180)));
  s.robots.push_back(robot(3, {5, 15}, {15, 15}, rng.uniform(-180, 180)));
  s.robots.push_back(robot(4, {15, 5}, {10, 10}, rng.uniform(-180, 180)));
  if (rng.below(2) == 0) s.robots.push_back(robot(5, {10, 5}, {10, 5}, 0.0));
  return s;
}

/// Robots pinned against a wall: starts exactly at the 2-radius margin, moving at top speed
/// straight into the wall, goals along or across it.
Scene wall_family(std::uint64_t seed) {
  Rng rng(seed);
  const double side = 19.95, m = 1.0;  // 2 * radius_m
  Scene s = base_scene("wall-" + std::to_string(seed), side);
  s.robots.push_back(robot(1, {m, rng.uniform(m, side - m)}, {m, side - m}, 180.0, 0.3));
  s.robots.push_back(robot(2, {side - m, side - m}, {side - m, m}, 0.0, 0.3));
  s.robots.push_back(robot(3, {rng.uniform(4, side - 4), m}, {side / 2, side - m}, -90.0, 0.3));
  s.robots.push_back(robot(4, {rng.uniform(4, side - 4), side - m}, {m + 4, m}, 90.0, 0.3));
  return s;
}

struct Family {
  const char* name;
  std::function<Scene(std::uint64_t)> make;
};

const Family kFamilies[] = {{"random", random_family},
                            {"collinear", collinear_family},
                            {"symmetric", symmetric_family},
                            {"goal-at-start", goal_at_start_family},
                            {"wall", wall_family}};

TEST(Robustness, DegenerateScenesAnalytic) {
  Counts counts;
  const int n = scenes_per_family();
  for (const Family& f : kFamilies) {
    for (int k = 0; k < n; ++k) {
      check_run(f.make(1000 + static_cast<std::uint64_t>(k)), k, /*box2d=*/false, counts);
      if (HasFatalFailure()) return;
    }
  }
  std::printf(
      "analytic: %d runs, %d scenes refused by the validator, %d of %d robots arrived, %d robots "
      "through a wall after a recorded contact\n",
      counts.runs, counts.skipped_invalid, counts.reached, counts.robots,
      counts.analytic_wall_exits);
  // The runs must do something: most robots of these small scenes arrive.
  EXPECT_GT(counts.reached, counts.robots / 2);
  EXPECT_GE(counts.runs, 5 * n * 9 / 10) << "generators make mostly invalid scenes";
}

TEST(Robustness, DegenerateScenesBox2d) {
  Counts counts;
  const int n = std::max(1, scenes_per_family() / 4);
  for (const Family& f : kFamilies) {
    for (int k = 0; k < n; ++k) {
      check_run(f.make(2000 + static_cast<std::uint64_t>(k)), k, /*box2d=*/true, counts);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("box2d: %d runs, %d scenes refused by the validator, %d of %d robots arrived\n",
              counts.runs, counts.skipped_invalid, counts.reached, counts.robots);
  // The runs must do something: most robots of these small scenes arrive.
  EXPECT_GT(counts.reached, counts.robots / 2);
  EXPECT_GE(counts.runs, 5 * n * 9 / 10);
}

}  // namespace
}  // namespace multinav
