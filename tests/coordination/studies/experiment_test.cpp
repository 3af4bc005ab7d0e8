// multinav compare's library: determinism across thread counts, summary numbers on a hand-checkable
// set, the paper table layout, bad inputs, and stopping.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "coordination/result_fields.hpp"
#include "coordination/studies/experiment_format.hpp"
#include "coordination/studies/experiment_summary.hpp"
#include "engine/trajectory.hpp"
#include "scenes/robot_model.hpp"

namespace multinav {
namespace {

ExperimentSpec small_spec(bool box2d) {
  ExperimentSpec spec;
  spec.scenes = random_experiment_scenes(3, 4, 11);
  spec.scenes.push_back({builtin_scene("head-on"), "built-in scene head-on"});
  spec.planners = {"straight", "pfm"};
  spec.strategies = {Strategy::one, Strategy::two};
  spec.presets = {Preset::safe, Preset::paper};
  spec.box2d = box2d;
  return spec;
}

TEST(Experiment, JobsAreSceneMajor) {
  const ExperimentSpec spec = small_spec(false);
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  ASSERT_EQ(jobs.size(), 4u * 2 * 2 * 2);
  EXPECT_EQ(jobs[1].preset, 1);
  EXPECT_EQ(jobs[2].strategy, 1);
  EXPECT_EQ(jobs[4].planner, 1);
  EXPECT_EQ(jobs[8].scene, 1);
}

TEST(Experiment, JobIndexIsTheJobListsOrder) {
  const ExperimentSpec spec = small_spec(false);
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  ASSERT_EQ(job_count(spec), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) EXPECT_EQ(job_index(spec, jobs[i]), i);
}

// A job run on its own (as a job handed out elsewhere would be) equals its place in the run.
TEST(Experiment, OneJobAloneEqualsItsPlaceInTheRun) {
  const ExperimentSpec spec = small_spec(false);
  const ExperimentRun all = run_experiment(spec, 2);
  ASSERT_TRUE(all.complete);
  const auto planners = make_experiment_planners(spec);
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  for (const std::size_t i : {std::size_t{0}, jobs.size() / 2, jobs.size() - 1}) {
    const JobResult alone = run_experiment_job(spec, planners, jobs[i], {});
    const JobResult& placed = all.results[i];
    EXPECT_EQ(placed.job.scene, jobs[i].scene);
    EXPECT_EQ(placed.job.preset, jobs[i].preset);
    for (const ResultField& f : result_fields()) {
      EXPECT_EQ(result_json(f, alone.run, false), result_json(f, placed.run, false))
          << "job " << i << ": " << f.name;
    }
    ASSERT_EQ(alone.run.robots.size(), placed.run.robots.size());
    for (std::size_t k = 0; k < alone.run.robots.size(); ++k) {
      EXPECT_EQ(alone.run.robots[k].travel_time_s, placed.run.robots[k].travel_time_s);
    }
  }
}

TEST(Experiment, RandomScenesUsePaperDensityAndDerivedSeeds) {
  const auto a = random_experiment_scenes(2, 8, 5);
  const auto b = random_experiment_scenes(2, 8, 5);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].scene.name, "random-0");
  EXPECT_DOUBLE_EQ(a[0].scene.arena_w, 19.95);
  EXPECT_EQ(scene_to_json(a[1].scene), scene_to_json(b[1].scene));
  EXPECT_NE(scene_to_json(a[0].scene)["robots"], scene_to_json(a[1].scene)["robots"]);
  const auto big = random_experiment_scenes(1, 800, 5);
  EXPECT_NEAR(big[0].scene.arena_w, 199.5, 0.01);  // 100 x the robots, 10 x the side
}

TEST(Experiment, ResultsDoNotDependOnThreadCount) {
  for (const bool box2d : {false, true}) {
    const ExperimentSpec spec = small_spec(box2d);
    const ExperimentRun one = run_experiment(spec, 1);
    const ExperimentRun two = run_experiment(spec, 2);
    const ExperimentRun many = run_experiment(spec, 7);
    ASSERT_TRUE(one.complete && two.complete && many.complete);
    CompareOutput json_out{CompareFormat::json, CompareLayout::summary, false};
    const std::string reference = format_experiment(spec, one.results, json_out);
    EXPECT_EQ(reference, format_experiment(spec, two.results, json_out));
    EXPECT_EQ(reference, format_experiment(spec, many.results, json_out));
    CompareOutput md{CompareFormat::md, CompareLayout::paper_table, false};
    EXPECT_EQ(format_experiment(spec, one.results, md), format_experiment(spec, two.results, md));
  }
}

// Two scenes, two planners, one strategy and preset, results made up so that every number can be
// checked by hand.
struct HandSet {
  ExperimentSpec spec;
  std::vector<JobResult> results;
};

HandSet hand_set() {
  HandSet h;
  h.spec.scenes = {{builtin_scene("head-on"), "a"}, {builtin_scene("crossing"), "b"}};
  h.spec.scenes[1].scene.name = "second";
  h.spec.planners = {"A", "B"};
  h.spec.strategies = {Strategy::two};
  h.spec.presets = {Preset::safe};
  auto job = [](int scene, int planner, double t1, double t2, double line, bool free,
                bool arrived) {
    JobResult r;
    r.job = {scene, planner, 0, 0};
    for (const double t : {t1, t2}) {
      RobotResult robot;
      robot.travel_time_s = t;
      robot.straight_line_time_s = line / 2;
      robot.reached = true;
      r.run.robots.push_back(robot);
    }
    r.run.robots[0].violations = 1;
    r.run.robots[1].reached = arrived;
    r.run.total_travel_time_s = t1 + t2;
    r.run.straight_line_time_sum_s = line;
    r.run.collision_free = free;
    r.run.robot_contacts = free ? 0 : 2;
    r.run.all_reached = arrived;
    r.run.min_clearance_m = t1 / 4;
    r.run.planner_calls = 10;
    r.run.planning_cpu_s = 0.001;
    return r;
  };
  // Order: scene-major, then planner.
  h.results = {job(0, 0, 4, 6, 5, true, true),      // A: T 10, ratio 2
               job(0, 1, 6, 6, 5, true, true),      // B: T 12, ratio 2.4
               job(1, 0, 10, 10, 10, false, true),  // A: T 20, ratio 2, a contact
               job(1, 1, 5, 10, 10, true, true)};   // B: T 15, ratio 1.5
  return h;
}

TEST(Experiment, SummaryNumbersByHand) {
  const HandSet h = hand_set();
  const ExperimentSummary sum = summarize_experiment(h.spec, h.results);
  ASSERT_EQ(sum.rows.size(), 2u);
  const SummaryRow& a = sum.rows[0];
  const SummaryRow& b = sum.rows[1];
  EXPECT_EQ(a.scenes, 2);
  EXPECT_DOUBLE_EQ(a.collision_free_rate, 0.5);
  EXPECT_DOUBLE_EQ(a.all_reached_rate, 1.0);
  EXPECT_DOUBLE_EQ(a.robot_contacts_per_scene, 1.0);
  EXPECT_DOUBLE_EQ(a.mean_ratio, 2.0);
  EXPECT_DOUBLE_EQ(a.median_ratio, 2.0);
  EXPECT_DOUBLE_EQ(a.mean_travel_time_s, 30.0 / 4);
  EXPECT_EQ(a.violations, 2);
  EXPECT_EQ(a.planner_calls, 20);
  EXPECT_DOUBLE_EQ(a.planning_cpu_per_call_s, 0.002 / 20);
  EXPECT_DOUBLE_EQ(b.collision_free_rate, 1.0);
  EXPECT_DOUBLE_EQ(b.mean_ratio, (2.4 + 1.5) / 2);
  EXPECT_DOUBLE_EQ(b.median_ratio, (2.4 + 1.5) / 2);
  EXPECT_DOUBLE_EQ(b.mean_travel_time_s, 27.0 / 4);
  // Wins count only scene 0: on scene 1 A had a contact.
  ASSERT_EQ(sum.wins.size(), 1u);
  EXPECT_EQ(sum.wins[0].eligible[0][1], 1);
  EXPECT_EQ(sum.wins[0].eligible[1][0], 1);
  EXPECT_EQ(sum.wins[0].wins[0][1], 1);
  EXPECT_EQ(sum.wins[0].wins[1][0], 0);
}

TEST(Experiment, PaperTableLayout) {
  const HandSet h = hand_set();
  CompareOutput out{CompareFormat::md, CompareLayout::paper_table, false};
  const std::string md = format_experiment(h.spec, h.results, out);
  EXPECT_NE(md.find("| robot | head-on A | head-on B | second A | second B |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 | 4.00 | 6.00 | 10.00 | 5.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| total T [s] | 10.00 | 12.00 | 20.00 | 15.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| contacts robot-robot | 0 | 0 | 2 | 0 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("CPU"), std::string::npos) << "no timings asked for";
  out.timings = true;
  EXPECT_NE(format_experiment(h.spec, h.results, out).find("planning CPU per run [ms]"),
            std::string::npos);
  CompareOutput csv{CompareFormat::csv, CompareLayout::summary, false};
  const std::string text = format_experiment(h.spec, h.results, csv);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "planner,strategy,preset,scenes,collision_free_rate,all_arrived_rate,"
            "robot_contacts_per_scene,wall_contacts_per_scene,mean_T_over_straight,"
            "median_T_over_straight,max_T_over_straight,min_clearance_m,mean_travel_time_s,"
            "violations");
  // A: ratios 2 and 2 (max 2), clearances 1.0 and 2.5 (min 1.0).
  EXPECT_NE(text.find("\nA,2,safe,2,0.5000,1.0000,1.000,0.000,2.0000,2.0000,2.0000,1.000,7.50,2\n"),
            std::string::npos)
      << text;
}

// Issue 28: every markdown line fits 120 characters (the summary shows its main columns, a wide
// paper table is split, repeating the label column), and the runs that did not complete are
// named; csv keeps every column.
TEST(Experiment, MarkdownFitsAndNamesIncompleteRuns) {
  HandSet h = hand_set();
  auto widest = [](const std::string& text) {
    std::size_t widest = 0, start = 0;
    for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      if (text.compare(start, 1, "|") == 0) widest = std::max(widest, end - start);
    }
    return widest;
  };
  CompareOutput summary{CompareFormat::md, CompareLayout::summary, true};
  const std::string md = format_experiment(h.spec, h.results, summary);
  EXPECT_LE(widest(md), 120u) << md;
  EXPECT_NE(md.find("| planner | strategy | preset | collision-free | all arrived |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("More columns in --format csv or json: scenes, wall contacts/scene"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Did not complete (strategy 2, preset safe;"), std::string::npos) << md;
  EXPECT_NE(md.find("- A: 1 of 2: second (contact)\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("- B:"), std::string::npos) << md;
  CompareOutput csv{CompareFormat::csv, CompareLayout::summary, true};
  const std::string text = format_experiment(h.spec, h.results, csv);
  EXPECT_NE(text.find(",violations,planning_cpu_per_call_us,planning_cpu_s,physics_cpu_s\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("Did not complete"), std::string::npos);
  // Long scene names: the paper table splits into tables that each fit.
  h.spec.scenes[0].scene.name = std::string(40, 'a');
  h.spec.scenes[1].scene.name = std::string(40, 'b');
  CompareOutput paper{CompareFormat::md, CompareLayout::paper_table, false};
  const std::string split = format_experiment(h.spec, h.results, paper);
  EXPECT_LE(widest(split), 120u) << split;
  EXPECT_NE(
      split.find("| robot | " + std::string(40, 'a') + " A | " + std::string(40, 'a') + " B |\n"),
      std::string::npos)
      << split;
  EXPECT_NE(
      split.find("| robot | " + std::string(40, 'b') + " A | " + std::string(40, 'b') + " B |\n"),
      std::string::npos)
      << split;
  EXPECT_NE(split.find("- A: 1 of 2: " + std::string(40, 'b') + " (contact)"), std::string::npos)
      << split;
}

TEST(Experiment, BadInputIsRejectedBeforeAnythingRuns) {
  auto expect_invalid = [](const ExperimentSpec& spec, const std::string& needle) {
    try {
      run_experiment(spec, 1);
      ADD_FAILURE() << "accepted; expected an error mentioning " << needle;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  ExperimentSpec spec = small_spec(false);
  spec.planners = {};
  expect_invalid(spec, "no planners");
  spec = small_spec(false);
  spec.planners = {"pfm", "no-such-planner"};
  expect_invalid(spec, "no-such-planner");
  spec = small_spec(false);
  spec.strategies = {Strategy::two, Strategy::two};
  expect_invalid(spec, "strategies");
  spec = small_spec(false);
  spec.presets = {};
  expect_invalid(spec, "no presets");
  spec = small_spec(false);
  spec.scenes = {};
  expect_invalid(spec, "no scenes");
  spec = small_spec(false);
  spec.overrides = {{"dt_s", 1000.0}};
  expect_invalid(spec, "dt_s");
  spec = small_spec(false);
  spec.overrides = {{"no_such_param", 1.0}};
  expect_invalid(spec, "no_such_param");
  // Two robots starting on top of each other: the message names the scene's source.
  spec = small_spec(false);
  Scene bad = builtin_scene("head-on");
  bad.robots[1].start = bad.robots[0].start;
  spec.scenes.push_back({bad, "broken.json"});
  expect_invalid(spec, "broken.json");
  EXPECT_THROW(run_experiment(small_spec(false), 0), std::invalid_argument);
}

// Issue 25: a valid scene is never unfinishable by its time limit alone. The limit follows the
// scene, twice its longest straight-line time, with the preset's 640 s as the floor, unless
// the scene or --param sets it.
TEST(ParamsInForce, TheTimeLimitFollowsTheScene) {
  // The paper's density keeps 640 s (its longest straight line is far below 640 / 3 s).
  const Scene paper = builtin_scene("paper-3");
  EXPECT_EQ(params_in_force(paper, "p.json", Preset::safe, nullptr, {}).time_limit_s, 640.0);
  // Two robots 400 m apart: 400 / 0.3 plus the time to accelerate and brake, times 2.
  Scene far;
  far.name = "far";
  far.arena_w = 420.0;
  far.arena_h = 10.0;
  RobotSpec a;
  a.id = 1;
  a.start = Vec2(5.0, 5.0);
  a.goal = Vec2(405.0, 5.0);
  RobotSpec b = a;
  b.id = 2;
  b.start = Vec2(5.0, 2.0);
  b.goal = Vec2(55.0, 2.0);
  far.robots = {a, b};
  const RobotModel model = default_robot_model(preset_params(Preset::safe));
  const double longest = straight_line_time(400.0, 0.0, model);
  EXPECT_GT(longest, 400.0 / 0.3);
  const Params auto_limit = params_in_force(far, "far.json", Preset::safe, nullptr, {});
  EXPECT_EQ(kTimeLimitPerStraightTime, 2.0);
  EXPECT_DOUBLE_EQ(auto_limit.time_limit_s, 2.0 * longest);
  EXPECT_DOUBLE_EQ(scene_time_limit_s(far, preset_params(Preset::safe)), 2.0 * longest);
  // A robot's own model counts: at half the speed it takes about twice as long.
  far.robots[0].model.v_max = 0.15;
  EXPECT_GT(params_in_force(far, "far.json", Preset::safe, nullptr, {}).time_limit_s,
            1.9 * auto_limit.time_limit_s);
  // Set by --param or by the scene: used as given, even below the floor or the straight line.
  EXPECT_EQ(
      params_in_force(far, "far.json", Preset::safe, nullptr, {{"time_limit_s", 100}}).time_limit_s,
      100.0);
  far.params = {{"time_limit_s", 50}};
  EXPECT_EQ(params_in_force(far, "far.json", Preset::safe, nullptr, {}).time_limit_s, 50.0);
  // Never beyond the parameter's limit.
  Params slow = preset_params(Preset::safe);
  slow.v_max = 1e-4;
  slow.approach_min_speed = 0.0;
  far.params = nlohmann::json::object();
  EXPECT_EQ(scene_time_limit_s(far, slow), kMaxTimeLimitS);
}

// run, compare and the Python bindings resolve parameters through params_in_force, so an
// override or a bad combination reads the same whichever command ran.
TEST(ParamsInForce, NamesTheOverrideOrTheScene) {
  const Scene scene = builtin_scene("crossing");
  EXPECT_NO_THROW(params_in_force(scene, "s.json", Preset::safe, nullptr, {}));
  try {
    params_in_force(scene, "s.json", Preset::safe, nullptr, {{"dt_s", 0}});
    ADD_FAILURE() << "accepted dt_s 0";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--param dt_s: 0.0 is out of range [0.1, 120]");
  }
  try {
    params_in_force(scene, "s.json", Preset::paper, nullptr, {{"d_min_m", 0.5}});
    ADD_FAILURE() << "accepted d_min_m 0.5";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "s.json");
    EXPECT_EQ(e.field(), "parameters in force (preset paper, --param)");
    EXPECT_EQ(e.problem().rfind("d_min_m (0.5) must exceed 2 * radius_m", 0), 0u) << e.what();
  }
}

TEST(Experiment, StopBeforeTheFirstJobRunsNothing) {
  int calls = 0;
  const ExperimentRun run = run_experiment(
      small_spec(false), 2, [&](int, int) { ++calls; }, [] { return true; });
  EXPECT_FALSE(run.complete);
  EXPECT_EQ(run.done, 0);
  EXPECT_TRUE(run.results.empty());
  EXPECT_EQ(calls, 0);
}

TEST(Experiment, StopAfterSomeJobsGivesNoPartialResults) {
  int done_seen = 0;
  const ExperimentRun run = run_experiment(
      small_spec(false), 1, [&](int done, int) { done_seen = done; },
      [&] { return done_seen >= 3; });
  EXPECT_FALSE(run.complete);
  EXPECT_EQ(run.done, 3);
  EXPECT_TRUE(run.results.empty());
}

TEST(Experiment, ProgressCountsEveryJob) {
  int last = 0, total_seen = 0;
  const ExperimentSpec spec = small_spec(false);
  const ExperimentRun run = run_experiment(spec, 2, [&](int done, int total) {
    EXPECT_EQ(done, last + 1);
    last = done;
    total_seen = total;
  });
  EXPECT_TRUE(run.complete);
  EXPECT_EQ(last, 32);
  EXPECT_EQ(total_seen, 32);
}

}  // namespace
}  // namespace multinav
