// Coordination (SPEC 7) and the run loop (SPEC 2, 8): who yields in Strategy 2, partial
// coordination geometry, contacts caught end to end, travel-time bookkeeping, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "../fleet_defaults.hpp"
#include "coordination/interval_planner.hpp"
#include "coordination/partial_coordination.hpp"
#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

// A planner that answers with a fixed deviation per robot id, to steer Strategy 2.
class FixedPlanner final : public Planner {
 public:
  FixedPlanner(double dev_robot1, double dev_robot2) : dev1_(dev_robot1), dev2_(dev_robot2) {}
  std::string_view name() const override { return "fixed"; }
  PlanCommand plan(const PlanRequest& r) const override {
    return {r.robots[r.self].id == 1 ? dev1_ : dev2_, r.params.a_max};
  }

 private:
  double dev1_, dev2_;
};

Snapshot head_on_snapshot() {
  RobotView a, b;
  a.id = 1;
  a.state = {Vec2(7, 10), 0.0, 0.3};
  a.goal = Vec2(17, 10);
  b.id = 2;
  b.state = {Vec2(10, 10), kPi, 0.3};
  b.goal = Vec2(0.5 + 2, 10);
  return {a, b};
}

std::vector<Decision> decide(const Planner& planner, Strategy strategy, const Params& params) {
  const Snapshot robots = head_on_snapshot();
  std::vector<RobotMemory> memory(robots.size());
  std::vector<Decision> decisions;
  IntervalContext ctx{params, planner, strategy, 0, Arena{19.95, 19.95}, {}};
  plan_interval(ctx, robots, memory, &decisions);
  return decisions;
}

Role role_of(const std::vector<Decision>& ds, int robot) {
  for (const Decision& d : ds) {
    if (d.robot == robot && d.round == 0) return d.role;
  }
  ADD_FAILURE() << "no decision for robot " << robot;
  return Role::free;
}

TEST(Strategy2, TheRobotWithTheSmallerDeviationKeepsItsPlan) {
  const Params params = preset_params(Preset::safe);
  {
    const FixedPlanner planner(deg_to_rad(10), deg_to_rad(-30));
    const auto ds = decide(planner, Strategy::two, params);
    EXPECT_EQ(role_of(ds, 0), Role::zero);
    EXPECT_EQ(role_of(ds, 1), Role::partial);
    // The keeper's decision is its planner's output.
    EXPECT_NEAR(ds[0].deviation_rad, deg_to_rad(10), 1e-9);
  }
  {
    const FixedPlanner planner(deg_to_rad(-40), deg_to_rad(5));
    const auto ds = decide(planner, Strategy::two, params);
    EXPECT_EQ(role_of(ds, 0), Role::partial);
    EXPECT_EQ(role_of(ds, 1), Role::zero);
  }
  {  // tie: the higher id yields
    const FixedPlanner planner(deg_to_rad(20), deg_to_rad(-20));
    const auto ds = decide(planner, Strategy::two, params);
    EXPECT_EQ(role_of(ds, 0), Role::zero);
    EXPECT_EQ(role_of(ds, 1), Role::partial);
  }
}

TEST(Strategy1, BothFollowTheirPlanners) {
  const Params params = preset_params(Preset::safe);
  const FixedPlanner planner(deg_to_rad(10), deg_to_rad(-30));
  const auto ds = decide(planner, Strategy::one, params);
  ASSERT_EQ(ds.size(), 2u);  // no decision rounds after Strategy 1
  EXPECT_EQ(role_of(ds, 0), Role::zero);
  EXPECT_EQ(role_of(ds, 1), Role::zero);
  EXPECT_NEAR(ds[1].deviation_rad, deg_to_rad(-30), 1e-9);
}

TEST(PartialCoordination, TangentHeadingGrazesTheDminCircle) {
  const Params params = preset_params(Preset::paper);
  RobotView self;
  self.state = {Vec2(0, 0), 0.0, 0.3};
  self.goal = Vec2(20, 0);
  RobotView other;
  other.state = {Vec2(8, 0), 0.0, 0.0};
  // A standing obstacle: the heading is a tangent of the d_min circle, i.e. asin(d_min / 8) off.
  const double h = tangent_heading(self, 0.0, other, Vec2::Zero(), params);
  EXPECT_NEAR(std::abs(h), std::asin(params.d_min_m / 8.0), 1e-9);
  // Inside d_min: straight away from the other (clipped to the goal line +- 90 deg).
  other.state.p = Vec2(-2, 1);
  const double away = tangent_heading(self, 0.0, other, Vec2::Zero(), params);
  EXPECT_NEAR(away, std::atan2(-1.0, 2.0), 1e-9);
}

TEST(PartialCoordination, SampledHeadingKeepsTheClearanceOrSaysItCannot) {
  Params params = preset_params(Preset::safe);
  params.partial_coordination = PartialCoordination::sampled;
  Snapshot robots = head_on_snapshot();
  robots[1].state.p = Vec2(13, 10);
  PathBook book;
  book.reset(2, params);
  const Trajectory other_path =
      make_segment(robots[1].state, kPi, params.a_max, params.horizon_s, params);
  book.set(1, other_path);
  const std::vector<int> neighbors{1};
  const SampledChoice choice =
      sampled_heading(robots, 0, params.a_max, neighbors, book, params, Arena{19.95, 19.95});
  ASSERT_TRUE(choice.clear);
  for (int k = 0; k < book.count(); ++k) {
    const double t = k * book.step();
    EXPECT_GE((choice.path.path.state_at(t).p - other_path.state_at(t).p).norm(),
              params.path_clearance_m - 1e-9);
  }
  EXPECT_LT(choice.path.heading, 0.0);  // clockwise first: keep right
}

// Scored coordination against a neighbour driving straight at robot 0 (head-on, 6 m apart).
struct ScoredFixture {
  Params params = preset_params(Preset::safe);
  Snapshot robots = head_on_snapshot();
  PathBook book;
  std::vector<int> neighbors{1};
  Arena arena{19.95, 19.95};
  Trajectory other_path;

  ScoredFixture() {
    robots[1].state.p = Vec2(13, 10);
    book.reset(2, params);
    other_path = make_segment(robots[1].state, kPi, params.a_max, params.horizon_s, params);
    book.set(1, other_path);
  }
  CheckedPath command(double deviation) const {
    const double heading = robots[0].goal_heading() + deviation;
    return {make_segment(robots[0].state, heading, params.a_max, params.horizon_s, params), heading,
            params.a_max, 0};
  }
  SampledChoice choose(const CheckedPath& own, const PreviousChoice& previous = {}) const {
    return scored_motion(robots, 0, params.a_max, own, neighbors, book, previous, params, arena);
  }
};

TEST(ScoredCoordination, KeepsThePlannersCommandWhenItIsSafe) {
  ScoredFixture f;
  f.robots[1].state.p = Vec2(13, 16);  // far off the line: the straight command is safe
  f.other_path = make_segment(f.robots[1].state, kPi, f.params.a_max, f.params.horizon_s, f.params);
  f.book.set(1, f.other_path);
  const CheckedPath own = f.command(deg_to_rad(20.0));
  const SampledChoice choice = f.choose(own);
  EXPECT_TRUE(choice.own);
  EXPECT_TRUE(choice.clear);
  EXPECT_DOUBLE_EQ(choice.path.heading, own.heading);
}

TEST(ScoredCoordination, TakesTheEarliestArrivalAmongSafeMotionsAndKeepsRight) {
  ScoredFixture f;
  f.params.keep_right_s = 0.0;
  const SampledChoice choice = f.choose(f.command(0.0));
  ASSERT_TRUE(choice.clear);
  EXPECT_FALSE(choice.own);  // straight on would meet the other robot
  EXPECT_TRUE(keeps_clear(f.robots, 0, choice.path.path, f.neighbors, f.book, f.params, f.arena));
  for (int k = 0; k < f.book.count(); ++k) {
    const double t = k * f.book.step();
    EXPECT_GE((choice.path.path.state_at(t).p - f.other_path.state_at(t).p).norm(),
              f.params.path_clearance_m - 1e-9);
  }
  // No safe heading on the grid (at the planner's acceleration) arrives earlier.
  const double chosen = predicted_arrival_s(choice.path.path, f.robots[0], f.params);
  int safe = 0;
  for (int deg = -90; deg <= 90; deg += 5) {
    const CheckedPath c = f.command(deg_to_rad(deg));
    if (!keeps_clear(f.robots, 0, c.path, f.neighbors, f.book, f.params, f.arena)) continue;
    ++safe;
    EXPECT_LE(chosen, predicted_arrival_s(c.path, f.robots[0], f.params) + 1e-9) << deg;
  }
  EXPECT_GT(safe, 0);
  // With the two sides equally good, the bias passes on the right (clockwise).
  ScoredFixture g;
  const SampledChoice right = g.choose(g.command(0.0));
  EXPECT_LT(wrap_angle(right.path.heading - g.robots[0].goal_heading()), 0.0);
}

TEST(ScoredCoordination, HysteresisKeepsThePreviousSide) {
  ScoredFixture f;
  f.params.hysteresis_s = 5.0;
  const double left = deg_to_rad(30.0);
  const PreviousChoice previous{true, f.robots[0].goal_heading() + left, left};
  const SampledChoice choice = f.choose(f.command(0.0), previous);
  ASSERT_TRUE(choice.clear);
  EXPECT_GT(wrap_angle(choice.path.heading - f.robots[0].goal_heading()), 0.0);
  // Without hysteresis the same situation passes on the right.
  f.params.hysteresis_s = 0.0;
  const SampledChoice free_choice = f.choose(f.command(0.0), previous);
  EXPECT_LT(wrap_angle(free_choice.path.heading - f.robots[0].goal_heading()), 0.0);
}

TEST(ScoredCoordination, NeverPlansOutOfTheArenaOverTheLookAhead) {
  ScoredFixture f;
  // Robot 0 drives along the south wall towards the west wall; its goal is north-west. The
  // planner's command (straight at the west wall) leaves the arena within the look-ahead.
  f.robots[0].state = {Vec2(2.5, 1.6), kPi, 0.3};
  f.robots[0].goal = Vec2(1.5, 12.0);
  f.robots[1].state = {Vec2(15, 15), 0.0, 0.0};
  f.other_path = Trajectory(f.robots[1].state);
  f.book.set(1, f.other_path);
  const CheckedPath own{
      make_segment(f.robots[0].state, kPi, f.params.a_max, f.params.horizon_s, f.params), kPi,
      f.params.a_max, 0};
  ASSERT_FALSE(keeps_clear(f.robots, 0, own.path, {}, f.book, f.params, f.arena));
  const SampledChoice choice = f.choose(own);
  ASSERT_TRUE(choice.clear);
  const double start_out =
      f.arena.outside_m(f.robots[0].state.p, f.params.radius_m, Arena::kPlanGapM);
  for (int k = 0; k <= 80; ++k) {
    const Vec2 p = choice.path.path.state_at(0.1 * k).p;
    EXPECT_LE(f.arena.outside_m(p, f.params.radius_m, Arena::kPlanGapM), start_out + 1e-9) << k;
  }
}

Params resolved(const Scene& scene, Preset preset) {
  return resolve_params(scene, preset, scene.name);
}

TEST(Run, StraightHeadOnWithStrategy1IsCaughtByTheContactListener) {
  const Scene scene = builtin_scene("head-on");
  const Params params = resolved(scene, Preset::safe);
  const auto planner = make_planner("straight");
  RunOptions options;
  options.strategy = Strategy::one;
  const RunResult result = run_scene(scene, params, *planner, options);
  EXPECT_FALSE(result.collision_free);
  EXPECT_GE(result.robot_contacts, 1);
  ASSERT_FALSE(result.contacts.empty());
  EXPECT_EQ(result.contacts[0].a, 0);
  EXPECT_EQ(result.contacts[0].b, 1);
  EXPECT_NEAR(result.min_clearance_m, 2 * params.radius_m, 0.02);
}

TEST(Run, PfmWithStrategy2ResolvesTheHeadOnSwap) {
  const Scene scene = builtin_scene("head-on");
  const Params params = resolved(scene, Preset::safe);
  const auto planner = make_planner("pfm");
  const RunResult result = run_scene(scene, params, *planner, RunOptions{});
  EXPECT_TRUE(result.collision_free);
  EXPECT_TRUE(result.all_reached);
  EXPECT_GT(result.min_clearance_m, 2 * params.radius_m);
  for (const RobotResult& r : result.robots) {
    // T_i = U_i dT + T_rem, and never below the straight-line bound.
    EXPECT_NEAR(r.travel_time_s, r.intervals * params.dt_s + r.t_rem_s, 1e-9);
    EXPECT_GE(r.t_rem_s, 0.0);
    EXPECT_LT(r.t_rem_s, params.dt_s + 1e-9);
    EXPECT_GE(r.travel_time_s, r.straight_line_time_s);
    // The robot ends on its goal, and its path samples are at most 0.5 s apart.
    const PathSample& last = r.path.back();
    EXPECT_NEAR(std::hypot(last.x - scene.robots[&r - &result.robots[0]].goal.x(),
                           last.y - scene.robots[&r - &result.robots[0]].goal.y()),
                0.0, 0.01);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      EXPECT_LE(r.path[k].t - r.path[k - 1].t, 0.5 + 1e-9);
    }
  }
}

TEST(Run, LoneRobotTakesTheStraightLineTimeUnderSafe) {
  // One robot from rest, heading for its goal: accelerate at a_max, cruise, brake at b_max from
  // the braking distance, which is the bound itself; entry is checked every 0.25 s.
  Scene scene;
  scene.name = "lone";
  scene.robots = {{1, Vec2(2, 10), Vec2(17, 10), 0.0, 0.0, {}}};
  const Params params = resolved(scene, Preset::safe);
  const auto planner = make_planner("nn");
  const RunResult b = run_scene(scene, params, *planner, RunOptions{});
  ASSERT_TRUE(b.all_reached);
  // Box2D keeps positions in float: a millimetre's worth of time either way.
  EXPECT_GE(b.robots[0].travel_time_s, b.robots[0].straight_line_time_s - 1e-3);
  EXPECT_NEAR(b.robots[0].travel_time_s, straight_line_time(15.0, 0.0, params), 0.25);
}

// The symmetric scenes that deadlock velocity-obstacle methods resolve under the default, without
// any contact (robot or wall), every robot arriving, circle-8 within 1.30 of its bound.
TEST(Run, SymmetricScenesResolveWithoutContact) {
  Params safe = preset_params(Preset::safe);
  std::vector<std::pair<Scene, double>> scenes = {{builtin_scene("head-on"), 1.30},
                                                  {builtin_scene("crossing"), 1.30},
                                                  {builtin_scene("circle-8"), 1.30},
                                                  {circle_scene(16, 0.0, safe), 2.0},
                                                  {circle_scene(32, 0.0, safe), 2.0}};
  for (const auto& [scene, bound] : scenes) {
    SCOPED_TRACE(scene.name);
    const Params params = resolved(scene, Preset::safe);
    for (const char* name : {"nn", "straight"}) {
      SCOPED_TRACE(name);
      const RunResult result = run_scene(scene, params, *make_planner(name), RunOptions{});
      EXPECT_EQ(result.robot_contacts, 0);
      EXPECT_EQ(result.wall_contacts, 0);
      EXPECT_TRUE(result.collision_free);
      EXPECT_TRUE(result.all_reached);
      EXPECT_LE(result.total_travel_time_s, bound * result.straight_line_time_sum_s);
      // The separation holds up to the measured tracking error (parked robots: squeeze).
      EXPECT_GE(result.min_clearance_m,
                std::min(params.path_clearance_m, params.squeeze_clearance_m) - 1e-3);
    }
  }
}

TEST(Run, LoneRobotTravelTimeMatchesTheModel) {
  // One robot from rest, straight to its goal: free motion at a_max, then uniform braking from
  // d_min (paper preset); the analytic and Box2D runs agree on the arrival time.
  Scene scene;
  scene.name = "lone";
  scene.robots = {{1, Vec2(2, 10), Vec2(17, 10), 0.0, 0.0, {}}};
  const Params params = resolved(scene, Preset::paper);
  const auto planner = make_planner("pfm");
  RunOptions analytic;
  analytic.box2d = false;
  const RunResult a = run_scene(scene, params, *planner, analytic);
  const RunResult b = run_scene(scene, params, *planner, RunOptions{});
  ASSERT_TRUE(a.all_reached);
  ASSERT_TRUE(b.all_reached);
  // Box2D stores positions in float: the physics run lands within a millimetre's worth of time.
  EXPECT_NEAR(a.robots[0].travel_time_s, b.robots[0].travel_time_s, 1e-3);
  // 15 m: accelerate to 0.3 m/s (6 s, 0.9 m), cruise to d_min = 3.2 m before the goal, then
  // brake uniformly over 3.2 m at 0.3 m/s: 2 * 3.2 / 0.3 s. Entry is checked every 0.25 s.
  const double cruise = (15.0 - 0.9 - 3.2) / 0.3;
  EXPECT_NEAR(a.robots[0].travel_time_s, 6.0 + cruise + 2 * 3.2 / 0.3, 0.25);
}

TEST(Run, SameSceneTwiceGivesIdenticalReports) {
  const Scene scene = builtin_scene("crossing");
  for (const Preset preset : {Preset::safe, Preset::paper}) {
    const Params params = resolved(scene, preset);
    const auto planner = make_planner("pfm");
    const ReportHeader header{"pfm", Strategy::two, preset, /*timings=*/false};
    const std::string first =
        report_text(report_to_json(scene, params, header, run_scene(scene, params, *planner, {})));
    const std::string second =
        report_text(report_to_json(scene, params, header, run_scene(scene, params, *planner, {})));
    EXPECT_EQ(first, second);
    EXPECT_GT(first.size(), 1000u);
  }
}

TEST(Run, RobotOrderDoesNotChangeTheOutcome) {
  // Two-phase decisions: listing the robots in reverse gives the same travel times per id.
  const Scene scene = builtin_scene("paper-2");
  Scene reversed = scene;
  std::reverse(reversed.robots.begin(), reversed.robots.end());
  const Params params = resolved(scene, Preset::safe);
  const auto planner = make_planner("pfm");
  RunOptions options;
  options.box2d = false;  // Box2D's solver order depends on body order; the planning does not
  const RunResult a = run_scene(scene, params, *planner, options);
  const RunResult b = run_scene(reversed, params, *planner, options);
  for (const RobotResult& ra : a.robots) {
    const auto it = std::find_if(b.robots.begin(), b.robots.end(),
                                 [&](const RobotResult& rb) { return rb.id == ra.id; });
    ASSERT_NE(it, b.robots.end());
    EXPECT_NEAR(it->travel_time_s, ra.travel_time_s, 1e-9) << "robot " << ra.id;
  }
}

// The scene's robots heading for their goals at half speed, mid-run.
Snapshot moving_snapshot(const Scene& scene, const Params& params) {
  Snapshot snapshot(scene.robots.size());
  for (std::size_t i = 0; i < snapshot.size(); ++i) {
    const RobotSpec& spec = scene.robots[i];
    snapshot[i].id = spec.id;
    snapshot[i].goal = spec.goal;
    snapshot[i].state = {spec.start, heading_of(spec.goal - spec.start), 0.5 * params.v_max};
  }
  return snapshot;
}

Scene sparse_crowd(int robots, const Params& params) {
  RandomSceneDef def;
  def.robots = robots;
  def.seed = 7 + robots;
  def.arena_w = def.arena_h = 0.0;
  return random_scene(def, params);
}

// Seen in a random 16-robot scene: robot 4, on its way elsewhere, stopped 0.92 m from robot 10's
// goal, and robot 10, next to its goal, wants to drive onto it. Robot 4 gives way, but its
// braking cannot end the conflict (robot 10 would drive into it where it stands); when both were
// braked, neither moved again until the time limit. Now the one whose braking ends the conflict
// brakes, and the other moves out of the way.
TEST(Braking, TheRobotWhoseBrakingEndsTheConflictBrakesAndTheOtherMoves) {
  Params params = preset_params(Preset::safe);
  Snapshot robots(2);
  robots[0].id = 4;
  robots[0].state = {Vec2(18.0096, 14.0881), deg_to_rad(-70.35), 0.0};
  robots[0].goal = Vec2(22.4, 1.79);
  robots[1].id = 10;
  robots[1].state = {Vec2(19.3029, 13.9708), deg_to_rad(136.65), 0.0};
  robots[1].goal = Vec2(18.88, 14.37);
  ASSERT_LT((robots[1].goal - robots[0].state.p).norm(), 2.0 * params.radius_m);
  const std::vector<RobotMemory> memory(robots.size());
  const auto planner = make_planner("straight");
  const IntervalContext ctx{params, *planner, Strategy::two, 0, Arena{28.3, 28.3}, {}};
  const std::vector<RobotPlan> plans = plan_interval(ctx, robots, memory, nullptr);
  double moved = 0.0, closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 40; ++k) {
    const double t = params.dt_s * k / 40.0;
    const Vec2 a = plans[0].path.state_at(t).p, b = plans[1].path.state_at(t).p;
    closest = std::min(closest, (a - b).norm());
  }
  for (int i = 0; i < 2; ++i) {
    moved = std::max(moved, (plans[i].path.state_at(params.dt_s).p - robots[i].state.p).norm());
  }
  EXPECT_GT(moved, 0.05);
  // Robot 10, whose approach robot 4 could not get out of by braking, is the one held (at rest,
  // it stays); robot 4 drives away from robot 10's goal.
  EXPECT_LT((plans[1].path.state_at(params.dt_s).p - robots[1].state.p).norm(), 1e-9);
  EXPECT_GT((plans[0].path.state_at(params.dt_s).p - robots[1].goal).norm(),
            (robots[0].state.p - robots[1].goal).norm() + 1e-3);
  // What moves keeps its distance: no closer than the two are now.
  EXPECT_GE(closest, (robots[0].state.p - robots[1].state.p).norm() - 1e-6);
}

// A robot that escaped (turned beyond theta_max of its goal line, as nothing nearer was safe)
// ahead of a robot it yields to must not hold that escape heading merely because it stays safe:
// it does, for as long as the robot runs ahead of the other. The state is interval 8 of random
// scene 89 of `compare --random 200 --robots 8 --seed 1` (nn; robots 4 and 6, far off, left out):
// robot 8 (goal to the north-east) escaped south-east last interval, with robot 1 (right of way)
// coming down from the north and robot 3 next to it. Holding that heading first, robots 1 and 3
// swept it 7 m south, interval after interval (104.8 s against 31.6 s on its straight line;
// T / T_line 1.41 for the scene). With escapes_compete the held heading competes with the other
// escapes, and a better one wins.
TEST(ScoredCoordination, AnEscapeHeadingCompetesWithTheOtherEscapesInsteadOfBeingHeld) {
  const struct {
    int id;
    double x, y, heading, v, gx, gy;
    RobotPhase phase;
    bool coordinated;
    double previous_heading, previous_deviation;
  } rows[] = {
      {1, 9.911307334899902, 12.43555736541748, -1.464508981279214, 0.3, 10.01, 4.35,
       RobotPhase::moving, false, 0.0, 0.0},
      {2, 7.2942304611206055, 12.318826675415039, -0.9428871272461823, 0.3, 10.88, 9.73,
       RobotPhase::moving, false, 0.0, 0.0},
      {3, 11.89539909362793, 10.166810035705566, -2.605239982961809, 0.21907398772892805, 9.56,
       11.47, RobotPhase::moving, true, -2.605239982961809, 0.959931088596881},
      {5, 11.44956111907959, 13.247856140136719, -2.553338984150604, 0.3, 2.51, 2.93,
       RobotPhase::moving, true, -2.553338984150604, -0.2617993877991496},
      {7, 14.11721134185791, 4.867559909820557, 1.3776065328052873, 0.3, 16.7, 18.07,
       RobotPhase::moving, false, 0.0, 0.0},
      {8, 8.888042449951172, 9.86355972290039, -1.1961812525498954, 0.28751505815461037, 13.0,
       14.15, RobotPhase::moving, true, -1.1961812525498954, -1.9198621771937625},
  };
  Snapshot robots;
  std::vector<RobotMemory> memory;
  for (const auto& r : rows) {
    RobotView view;
    view.id = r.id;
    view.state = {Vec2(r.x, r.y), r.heading, r.v};
    view.goal = Vec2(r.gx, r.gy);
    view.phase = r.phase;
    robots.push_back(view);
    RobotMemory m;
    m.previous = {r.coordinated, r.previous_heading, r.previous_deviation};
    memory.push_back(m);
  }
  const auto planner = make_planner("nn");
  const int eight = 5;
  auto plans = [&](bool escapes_compete) {
    Params params = preset_params(Preset::safe);
    params.escapes_compete = escapes_compete;
    const IntervalContext ctx{params, *planner, Strategy::two, 8, Arena{19.95, 19.95}, {}};
    return plan_interval(ctx, robots, memory, nullptr);
  };
  const Params params = preset_params(Preset::safe);
  const RobotView& robot = robots[eight];
  const double escape = memory[eight].previous.heading;
  ASSERT_GT(std::abs(wrap_angle(escape - robot.goal_heading())), params.theta_max_rad());
  // As before: the escape heading is held.
  const RobotState held = plans(false)[eight].path.state_at(params.dt_s);
  EXPECT_NEAR(wrap_angle(held.heading - escape), 0.0, 1e-9);
  // Competing, another heading wins, and the robot ends the interval nearer its goal.
  const std::vector<RobotPlan> competing = plans(true);
  const RobotState end = competing[eight].path.state_at(params.dt_s);
  EXPECT_GT(std::abs(wrap_angle(end.heading - escape)), deg_to_rad(params.sample_step_deg));
  EXPECT_LT((robot.goal - end.p).norm(), (robot.goal - held.p).norm() - 0.02);
  // And it keeps its distance from every other robot's plan over the look-ahead.
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (static_cast<int>(j) == eight) continue;
    for (int k = 0; k <= 32; ++k) {
      const double t = params.horizon_s * k / 32.0;
      EXPECT_GE((competing[eight].path.state_at(t).p - competing[j].path.state_at(t).p).norm(),
                params.path_clearance_m - 1e-9)
          << "robot " << robots[j].id << " at t = " << t;
    }
  }
}

// The run keeps one workspace for all its intervals: whatever an earlier interval left in it (a
// larger crowd, a jammed circle, another preset or strategy) must not show in the next one's
// plans or decisions.
TEST(IntervalWorkspace, AReusedWorkspacePlansAsAFreshOne) {
  const auto planner = make_planner("pfm");
  IntervalWorkspace workspace;
  int partial = 0;
  for (const Preset preset : {Preset::safe, Preset::paper}) {
    const Params params = preset_params(preset);
    for (const Scene& scene : {circle_scene(24, 0.0, params), sparse_crowd(60, params),
                               circle_scene(8, 0.0, params), sparse_crowd(15, params)}) {
      for (const Strategy strategy : {Strategy::two, Strategy::one}) {
        const Snapshot snapshot = moving_snapshot(scene, params);
        const std::vector<RobotMemory> memory(snapshot.size());
        const IntervalContext ctx{params, *planner, strategy, 3, scene.arena(), {}};
        std::vector<Decision> fresh_decisions, reused_decisions;
        const std::vector<RobotPlan> fresh = plan_interval(ctx, snapshot, memory, &fresh_decisions);
        const std::span<const RobotPlan> reused =
            plan_interval(ctx, snapshot, memory, &reused_decisions, workspace);
        ASSERT_EQ(reused.size(), fresh.size());
        for (std::size_t i = 0; i < fresh.size(); ++i) {
          EXPECT_EQ(reused[i].approach, fresh[i].approach);
          EXPECT_EQ(reused[i].violations, fresh[i].violations);
          EXPECT_EQ(reused[i].choice.heading, fresh[i].choice.heading);
          EXPECT_EQ(reused[i].path.duration(), fresh[i].path.duration());
          for (const double t : {0.0, 0.5 * params.dt_s, params.dt_s, fresh[i].path.duration()}) {
            const RobotState a = reused[i].path.state_at(t), b = fresh[i].path.state_at(t);
            EXPECT_EQ(a.p, b.p);
            EXPECT_EQ(a.heading, b.heading);
            EXPECT_EQ(a.v, b.v);
          }
        }
        ASSERT_EQ(reused_decisions.size(), fresh_decisions.size());
        for (std::size_t k = 0; k < fresh_decisions.size(); ++k) {
          const Decision &a = reused_decisions[k], &b = fresh_decisions[k];
          EXPECT_EQ(a.round, b.round);
          EXPECT_EQ(a.robot, b.robot);
          EXPECT_EQ(a.critical, b.critical);
          EXPECT_EQ(a.deviation_rad, b.deviation_rad);
          EXPECT_EQ(a.accel, b.accel);
          EXPECT_EQ(a.role, b.role);
          partial += a.role == Role::partial;
        }
      }
    }
  }
  EXPECT_GT(partial, 0);  // the circles call for coordination
}

TEST(Report, HasTheDocumentedFields) {
  const Scene scene = builtin_scene("head-on");
  const Params params = resolved(scene, Preset::safe);
  const auto planner = make_planner("straight");
  RunOptions options;
  options.strategy = Strategy::one;
  const nlohmann::json report =
      report_to_json(scene, params, {"straight", Strategy::one, Preset::safe, true},
                     run_scene(scene, params, *planner, options));
  for (const char* key : {"scene", "planner", "strategy", "preset", "params", "collision_free",
                          "all_reached", "total_travel_time_s", "min_clearance_m", "planning_cpu_s",
                          "physics_cpu_s", "robots", "contacts", "decisions"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["format"], kReportFormat);
  EXPECT_FALSE(report["collision_free"].get<bool>());
  EXPECT_EQ(report["contacts"][0]["a"], 1);  // ids, not indices
  EXPECT_EQ(report["contacts"][0]["b"], 2);
  EXPECT_EQ(report["params"]["dt_s"], 2.0);
  // The closest approach is the head-on contact itself: robots 1 and 2, a diameter apart.
  EXPECT_EQ(report["closest_approach"]["a"], 1);
  EXPECT_EQ(report["closest_approach"]["b"], 2);
  EXPECT_NEAR(report["closest_approach"]["distance_m"].get<double>(), 1.0, 0.02);
  EXPECT_NEAR(report["closest_approach"]["point"][1].get<double>(), 10.0, 0.05);
  const nlohmann::json& robot = report["robots"][0];
  for (const char* key : {"id", "reached", "travel_time_s", "straight_line_time_s", "intervals",
                          "t_rem_s", "violations", "path"}) {
    EXPECT_TRUE(robot.contains(key)) << key;
  }
  EXPECT_EQ(robot["path"][0].size(), 4u);
}

}  // namespace
}  // namespace multinav
