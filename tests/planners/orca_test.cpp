// The ORCA baseline: half-plane geometry against hand-computed cases, the non-holonomic command,
// the planner's parameter defaults, and small encounters under Box2D.
#include "planners/orca_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "coordination/run.hpp"
#include "coordination/studies/experiment_format.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

void expect_vec(const Vec2& actual, const Vec2& expected, double tol = 1e-9) {
  EXPECT_NEAR(actual.x(), expected.x(), tol);
  EXPECT_NEAR(actual.y(), expected.y(), tol);
}

// Head-on, the relative velocity heading for the cut-off circle: A at 0 moving +x at 1, B at
// (10, 0) moving -x at 1, r = 2, tau = 2. The cut-off disk is centred at p / tau = (5, 0) with
// radius 1; x = (2, 0) is 2 short of it, so u = (2, 0), n = (-1, 0), and A, taking half, may
// approach at up to 1 + 1 = 2: {v : v_x <= 2}.
TEST(OrcaHalfPlane, CutOffCircleHeadOn) {
  const HalfPlane h = orca_half_plane(Vec2(10, 0), Vec2(1, 0), Vec2(-1, 0), 2.0, 2.0, 0.2, 0.5);
  expect_vec(h.normal, Vec2(-1, 0));
  expect_vec(h.point, Vec2(2, 0));
  EXPECT_LE(h.violation(Vec2(2, 5)), 1e-12);
  EXPECT_GT(h.violation(Vec2(2.1, 0)), 0.0);
}

// Nearest a leg: p = (10, 0), r = 2, tau = 10, x = (2, 0.1) (w = x - p / tau = (1, 0.1) points
// left of p). The left leg has direction (sqrt(96), 2) / 10; x's distance to that line is
// |cross(d, x)| = |0.9798 * 0.1 - 0.2 * 2| = 0.30202, along the outward normal (-0.2, 0.9798).
TEST(OrcaHalfPlane, LegCase) {
  const Vec2 va(1, 0.1), vb(-1, 0);
  const HalfPlane h = orca_half_plane(Vec2(10, 0), va, vb, 2.0, 10.0, 0.2, 0.5);
  const Vec2 d(std::sqrt(96.0) / 10.0, 0.2);
  const Vec2 n(-0.2, std::sqrt(96.0) / 10.0);
  expect_vec(h.normal, n);
  const double depth = std::abs(cross(d, va - vb));
  EXPECT_NEAR(depth, 0.30202, 1e-5);
  expect_vec(h.point, va + 0.5 * depth * n);
}

// Overlapping disks (|p| = 1 < r = 2): the cone is cut off at dt; the relative velocity must
// leave the disk D(p / dt, r / dt). Robots at rest: w = -p / dt = (-5, 0) for dt = 0.2, so
// n = (-1, 0) and |u| = r / dt - |w| = 10 - 5 = 5: each must separate at 2.5 within dt.
TEST(OrcaHalfPlane, OverlapUsesTheDecisionPeriod) {
  const HalfPlane h = orca_half_plane(Vec2(1, 0), Vec2(0, 0), Vec2(0, 0), 2.0, 5.0, 0.2, 0.5);
  expect_vec(h.normal, Vec2(-1, 0));
  expect_vec(h.point, Vec2(-2.5, 0));
}

// Both robots take half: B's half-plane is A's mirrored, and the velocities at the two boundaries
// have a relative velocity exactly on the velocity obstacle's boundary.
TEST(OrcaHalfPlane, EachRobotTakesHalf) {
  const Vec2 pa(0, 0), pb(6, 1.5), va(0.3, 0.05), vb(-0.25, 0.0);
  const double r = 1.1, tau = 5.0;
  const HalfPlane ha = orca_half_plane(pb - pa, va, vb, r, tau, 0.2, 0.5);
  const HalfPlane hb = orca_half_plane(pa - pb, vb, va, r, tau, 0.2, 0.5);
  expect_vec(hb.normal, -ha.normal);
  const Vec2 ua = 2.0 * (ha.point - va), ub = 2.0 * (hb.point - vb);
  expect_vec(ub, -ua);
  // vA + u/2 - (vB - u/2) = x + u is on the boundary: the disks touch exactly at some t <= tau.
  const Vec2 x = (va + 0.5 * ua) - (vb + 0.5 * ub);
  double closest = 1e9;
  for (int k = 1; k <= 200000; ++k) {
    const double t = tau * k / 200000.0;
    closest = std::min(closest, ((pb - pa) - x * t).norm());
  }
  EXPECT_NEAR(closest, r, 1e-4);
  // The full share (a robot that does not react) moves the boundary by all of u.
  const HalfPlane full = orca_half_plane(pb - pa, va, vb, r, tau, 0.2, 1.0);
  expect_vec(full.point, va + ua);
}

TEST(OrcaHalfPlane, WallKeepsTheDiskInside) {
  // Wall x >= 0, disk radius 0.5 at x = 2.5: 2 m free, horizon 4 s: may close in at 0.5 m/s.
  const HalfPlane h = wall_half_plane(Vec2(2.5, 7), Vec2(1, 0), 0.0, 0.5, 4.0, 0.2);
  EXPECT_LE(h.violation(Vec2(-0.5, 3)), 1e-12);
  EXPECT_GT(h.violation(Vec2(-0.51, 0)), 0.0);
  // Overlapping by 0.1: must get out within dt (0.5 m/s).
  const HalfPlane out = wall_half_plane(Vec2(0.4, 7), Vec2(1, 0), 0.0, 0.5, 4.0, 0.2);
  EXPECT_NEAR(out.violation(Vec2(0.5, 0)), 0.0, 1e-12);
  EXPECT_GT(out.violation(Vec2(0.49, 0)), 0.0);
}

TEST(OrcaCommand, StaysWithinTheTurnRateThetaMaxAndAccelerationLimits) {
  const Params p = preset_params(Preset::safe);
  RobotView r;
  r.state = {Vec2(5, 5), 0.0, 0.2};
  r.goal = Vec2(15, 5);
  const double max_turn = p.omega_max_rad_s() * 0.2;
  Params q = p;
  q.dt_s = 0.2;
  // A sharp left: the heading turns by omega_max dt; speed aims at |v| cos(remaining error).
  const PlanCommand left = orca_command(r, Vec2(0, 0.3), q);
  EXPECT_NEAR(left.deviation_rad, max_turn, 1e-12);
  EXPECT_NEAR(left.accel, -q.b_max, 1e-12);  // 0.3 cos(81 deg) = 0.047: brake as hard as allowed
  // Straight on, faster: accelerate at most a_max.
  const PlanCommand ahead = orca_command(r, Vec2(0.3, 0), q);
  EXPECT_NEAR(ahead.deviation_rad, 0.0, 1e-12);
  EXPECT_NEAR(ahead.accel, q.a_max, 1e-12);
  // Behind the robot: never beyond theta_max of the goal line.
  r.state.heading = deg_to_rad(85);
  const PlanCommand back = orca_command(r, Vec2(-0.1, 0.3), q);
  EXPECT_LE(back.deviation_rad, q.theta_max_rad() + 1e-12);
}

TEST(OrcaDefaults, LayerOverThePresetAndUnderSceneAndOverrides) {
  const OrcaPlanner orca;
  const Params safe = planner_preset_params(Preset::safe, orca);
  EXPECT_EQ(safe.dt_s, 0.2);
  EXPECT_EQ(safe.horizon_s, 4.0);
  EXPECT_EQ(safe.rounds, 1);
  EXPECT_EQ(safe.partial_coordination,
            PartialCoordination::scored);  // the preset's, not the planner's
  const Params paper = planner_preset_params(Preset::paper, orca);
  EXPECT_EQ(paper.dt_s, 0.2);
  EXPECT_EQ(paper.partial_coordination, PartialCoordination::tangent);
  EXPECT_EQ(paper.on_violation, OnViolation::turn_in_place);
  EXPECT_EQ(paper.approach_sees_others, false);  // the rest of the paper preset stays
  // A scene's params override the planner's defaults.
  Scene scene = builtin_scene("head-on");
  scene.params = nlohmann::json{{"dt_s", 0.25}};
  const Params resolved = resolve_params(scene, safe, "preset safe, planner orca", "test");
  EXPECT_EQ(resolved.dt_s, 0.25);
  EXPECT_EQ(resolved.horizon_s, 4.0);
  // Planners that declare nothing start from the bare preset.
  const std::unique_ptr<Planner> pfm = make_planner("pfm");
  EXPECT_EQ(params_to_json(planner_preset_params(Preset::paper, *pfm)),
            params_to_json(preset_params(Preset::paper)));
  // Reports of other planners do not list ORCA's parameters; ORCA's do.
  EXPECT_FALSE(params_to_json(safe, "pfm").contains("orca_time_horizon_s"));
  EXPECT_TRUE(params_to_json(safe, "orca").contains("orca_time_horizon_s"));
}

// compare runs orca with its defaults and says so; a comparison without orca says nothing new.
TEST(OrcaDefaults, CompareRunsAndListsThem) {
  ExperimentSpec spec;
  spec.scenes = random_experiment_scenes(2, 8, 3);
  spec.planners = {"pfm", "orca"};
  spec.strategies = {Strategy::one};
  spec.presets = {Preset::safe};
  const ExperimentRun run = run_experiment(spec, 1);
  ASSERT_TRUE(run.complete);
  CompareOutput md;
  md.timings = false;
  const std::string text = format_experiment(spec, run.results, md);
  EXPECT_NE(text.find("orca: dt_s=0.2 horizon_s=4"), std::string::npos) << text;
  CompareOutput js = md;
  js.format = CompareFormat::json;
  const nlohmann::json j = nlohmann::json::parse(format_experiment(spec, run.results, js));
  EXPECT_EQ(j.at("planner_param_defaults").at("orca").at("dt_s"), 0.2);
  // orca plans every 0.2 s: far more planner calls than pfm on the same scenes.
  EXPECT_GT(run.results[1].run.planner_calls, 5 * run.results[0].run.planner_calls);
  spec.planners = {"pfm"};
  const ExperimentRun alone = run_experiment(spec, 1);
  EXPECT_FALSE(nlohmann::json::parse(format_experiment(spec, alone.results, js))
                   .contains("planner_param_defaults"));
  EXPECT_EQ(format_experiment(spec, alone.results, md).find("Planner defaults"), std::string::npos);
}

// Issue 25: ORCA is reciprocal by itself and runs Strategy 1 unless asked otherwise; every other
// registered planner relies on coordination and runs Strategy 2.
TEST(OrcaDefaults, StrategyOneUnlessAsked) {
  for (const std::string& name : planner_names()) {
    const std::unique_ptr<Planner> planner = make_planner(name);
    EXPECT_EQ(planner->default_strategy(), name == "orca" ? Strategy::one : Strategy::two) << name;
    EXPECT_EQ(strategy_in_force(std::nullopt, *planner), planner->default_strategy()) << name;
    for (Strategy asked : {Strategy::one, Strategy::two}) {
      EXPECT_EQ(strategy_in_force(asked, *planner), asked) << name;
    }
  }
}

// compare's default entry runs each planner with its own strategy: orca's jobs are its Strategy 1
// runs, pfm's its Strategy 2 runs, result for result.
TEST(OrcaDefaults, CompareRunsEachPlannersOwnStrategy) {
  ExperimentSpec spec;
  spec.scenes = random_experiment_scenes(2, 8, 3);
  spec.planners = {"pfm", "orca"};
  spec.strategies = {std::nullopt, Strategy::one, Strategy::two};
  spec.presets = {Preset::safe};
  const std::vector<std::vector<Strategy>> ran = strategies_run(spec);
  EXPECT_EQ(ran,
            (std::vector<std::vector<Strategy>>{{Strategy::two, Strategy::one, Strategy::two},
                                                {Strategy::one, Strategy::one, Strategy::two}}));
  const ExperimentRun run = run_experiment(spec, 1);
  ASSERT_TRUE(run.complete);
  for (int s = 0; s < 2; ++s) {
    for (int p = 0; p < 2; ++p) {
      const RunResult& own = run.results[job_index(spec, {s, p, 0, 0})].run;
      const int same = p == 0 ? 2 : 1;  // the explicit entry the default must equal
      const RunResult& explicit_run = run.results[job_index(spec, {s, p, same, 0})].run;
      EXPECT_EQ(own.total_travel_time_s, explicit_run.total_travel_time_s) << s << " " << p;
      EXPECT_EQ(own.planner_calls, explicit_run.planner_calls) << s << " " << p;
      EXPECT_EQ(own.robot_contacts, explicit_run.robot_contacts) << s << " " << p;
    }
  }
  // orca's two strategies differ on these scenes, so the equality above can fail.
  EXPECT_NE(run.results[job_index(spec, {0, 1, 1, 0})].run.planner_calls,
            run.results[job_index(spec, {0, 1, 2, 0})].run.planner_calls);
}

RunResult run_orca(const std::string& name, Strategy strategy) {
  const OrcaPlanner orca;
  const Scene scene = builtin_scene(name);
  const Params params = resolve_params(scene, planner_preset_params(Preset::safe, orca),
                                       "preset safe, planner orca", name);
  RunOptions options;
  options.strategy = strategy;  // Box2D by default: the contact verdict
  options.path_every_s = 0.0;
  return run_scene(scene, params, orca, options);
}

TEST(OrcaBox2d, HeadOnPassesWithoutContact) {
  for (Strategy s : {Strategy::one, Strategy::two}) {
    const RunResult r = run_orca("head-on", s);
    EXPECT_TRUE(r.collision_free) << static_cast<int>(s);
    EXPECT_TRUE(r.all_reached) << static_cast<int>(s);
    EXPECT_EQ(r.wall_contacts, 0);
    EXPECT_GT(r.min_clearance_m, 2 * 0.5);
  }
}

TEST(OrcaBox2d, FourCrossingPassWithoutContact) {
  const RunResult r = run_orca("crossing", Strategy::one);
  EXPECT_TRUE(r.collision_free);
  EXPECT_TRUE(r.all_reached);
  EXPECT_EQ(r.wall_contacts, 0);
}

// docs/planners.md states the outcome of the circle of 8 (ORCA's classic symmetric case).
TEST(OrcaBox2d, CircleOfEightIsCollisionFree) {
  const RunResult r = run_orca("circle-8", Strategy::one);
  EXPECT_TRUE(r.collision_free);
  EXPECT_TRUE(r.all_reached);
}

// A robot in its end game does not react, and its final approach turns it onto the line to its
// goal at once: ORCA assumes that velocity for it, not its present heading's.
TEST(OrcaEndGame, AssumesTheLineToTheGoal) {
  RobotView r;
  r.state = {Vec2(0.0, 0.0), 0.0, 0.3};  // heading +x at 0.3 m/s
  r.goal = Vec2(0.0, -0.8);              // goal straight below
  r.phase = RobotPhase::approach;
  expect_vec(end_game_velocity(r), Vec2(0.0, -0.3));
  r.phase = RobotPhase::parked;
  expect_vec(end_game_velocity(r), Vec2::Zero());
}

// Issue 25: contact regressions under Box2D, on random 8-robot scenes (`multinav scene random
// --seed K`) where a robot driving its blind final approach used to touch an ORCA robot that had
// assumed its old heading (one or two robot-robot contacts each before end_game_velocity).
TEST(OrcaBox2d, FinalApproachesDoNotTouchOnSeededScenes) {
  const OrcaPlanner orca;
  for (const std::uint64_t seed : {1005u, 1250u, 1402u, 1416u, 1496u, 1533u, 1599u}) {
    RandomSceneDef def;
    def.robots = 8;
    def.seed = seed;
    def.arena_w = def.arena_h = 0.0;  // the paper's density, as the command line's default
    const Scene scene = random_scene(def, preset_params(Preset::safe));
    const Params params = resolve_params(scene, planner_preset_params(Preset::safe, orca),
                                         "preset safe, planner orca", "test");
    RunOptions options;
    options.strategy = orca.default_strategy();
    options.path_every_s = 0.0;
    const RunResult r = run_scene(scene, params, orca, options);
    EXPECT_EQ(r.robot_contacts, 0) << "seed " << seed;
    EXPECT_EQ(r.wall_contacts, 0) << "seed " << seed;
    EXPECT_TRUE(r.all_reached) << "seed " << seed;
  }
}

}  // namespace
}  // namespace multinav
