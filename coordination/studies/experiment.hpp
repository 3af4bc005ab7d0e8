// Experiments at scale: run every (scene, planner, strategy, preset) combination on a bounded
// thread pool and summarise the outcomes (`multinav compare`). Each job is a pure function of its
// inputs (run_scene is deterministic), and results are stored by job index, so everything but the
// CPU timings is identical for any thread count; the outputs can leave the timings out
// (CompareOutput::timings) and are then byte-identical.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordination/cost.hpp"
#include "coordination/interval_planner.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/scene.hpp"

namespace multinav {

/// Parameter overrides by name, in the order given (`--param NAME=VALUE`).
using ParamOverrides = std::vector<std::pair<std::string, nlohmann::json>>;

/// One scene of an experiment, with the name used in messages and tables.
struct ExperimentScene {
  Scene scene;
  /// Where the scene came from ("paper-3", "scenes/x.json", "random k=4 seed=..."), for messages.
  std::string source;
};

/// What to run: the cross product scenes x planners x strategies x presets.
struct ExperimentSpec {
  std::vector<ExperimentScene> scenes;
  /// Planner names (make_planner); at least one, no duplicates.
  std::vector<std::string> planners;
  /// At least one, no duplicates.
  std::vector<Strategy> strategies;
  /// At least one, no duplicates.
  std::vector<Preset> presets;
  /// Parameter overrides applied over each preset and each scene's own params (`--param`).
  ParamOverrides overrides;
  PlannerConfig planner_config;
  /// Box2D verification (true) or the planner-level analytic model.
  bool box2d = true;
  /// Budget of each run (no paths are recorded); check_experiment refuses a scene past it.
  RunBudget budget;
};

/// Random scenes of the paper's setting at its density (8 robots on 19.95 x 19.95 m, arena side
/// growing as sqrt(robots)): scene k (k = 0 .. count - 1) is random_scene with seed
/// derive_seed(seed, k) and the safe preset's geometry, named "random-<k>". Throws SceneError.
std::vector<ExperimentScene> random_experiment_scenes(int count, int robots, std::uint64_t seed);

/// The jobs in order: scene-major, then planner, strategy, preset (job index = the order below).
struct ExperimentJob {
  int scene = 0, planner = 0, strategy = 0, preset = 0;
};
std::vector<ExperimentJob> experiment_jobs(const ExperimentSpec& spec);

/// The CPU time of one job's planning and physics [s]: the only numbers that differ between
/// identical runs.
struct JobTimings {
  double planning_cpu_s = 0.0;
  double physics_cpu_s = 0.0;
};

/// The outcome of one job: its run's result (no paths or decisions are recorded), whose fields
/// result_fields() lists (coordination/result_fields.hpp).
struct JobResult {
  ExperimentJob job;
  RunResult run;
};

/// The parameters one run uses: the preset, then the planner's declared defaults (when given),
/// then the scene's params, then `overrides` (`--param`); checks them and validates the scene
/// against them. Throws InputError naming the override ("--param dt_s: ...") or `source`.
Params params_in_force(const Scene& scene, const std::string& source, Preset preset,
                       const Planner* planner, const ParamOverrides& overrides);

/// Checks the spec before anything runs: non-empty, duplicate-free lists, known planners, every
/// scene valid under every preset with the overrides and within the run budget (estimate_run_cost;
/// std::invalid_argument naming the scene). Throws std::invalid_argument (lists,
/// planners, overrides) or SceneError (a scene, naming its source).
void check_experiment(const ExperimentSpec& spec);

/// Progress: called after each job with (jobs done, jobs total), from worker threads but never
/// concurrently.
using ExperimentProgress = std::function<void(int done, int total)>;
/// Polled before each job and before every interval of the running jobs; when it returns true no
/// further job starts and the running ones end at their next interval. May be called from several
/// worker threads at once.
using ExperimentStop = std::function<bool()>;

struct ExperimentRun {
  /// One entry per job, in experiment_jobs order. When stopped, only `done` jobs have run and
  /// `complete` is false; the vector is then empty (a partial set would not be a clean sample).
  std::vector<JobResult> results;
  bool complete = false;
  int done = 0;
};

/// Runs every job with `threads` workers (in [1, 256]). Checks the spec first (check_experiment).
/// The first failing job (lowest index) rethrows its exception after the others finished.
ExperimentRun run_experiment(const ExperimentSpec& spec, int threads,
                             const ExperimentProgress& progress = {},
                             const ExperimentStop& stop = {});

// ------------------------------------------------------------------------------------------------
// Summaries

/// One row of the many-scene summary: one (planner, strategy, preset).
struct SummaryRow {
  int planner = 0, strategy = 0, preset = 0;
  int scenes = 0;
  double collision_free_rate = 0.0;
  double all_reached_rate = 0.0;
  double robot_contacts_per_scene = 0.0;
  double wall_contacts_per_scene = 0.0;
  /// Mean and median over scenes of T / sum(straight_line_time_s) (scenes with a positive sum).
  double mean_ratio = 0.0, median_ratio = 0.0, max_ratio = 0.0;
  /// Smallest min_clearance_m over the scenes [m] (+inf when no pair ever came within range).
  double min_clearance_m = 0.0;
  /// Mean travel time of a robot [s] (over every robot of every scene).
  double mean_travel_time_s = 0.0;
  /// Violations summed over scenes.
  long long violations = 0;
  long long planner_calls = 0;
  /// Sum of the jobs' timings, and planning CPU per planner call [s].
  JobTimings timings;
  double planning_cpu_per_call_s = 0.0;
};

/// Pairwise wins on T for one (strategy, preset): wins[a][b] = scenes where planner a's total
/// travel time is strictly below planner b's, counted only on scenes where both runs were
/// collision-free and all robots arrived (eligible[a][b] of them).
struct WinMatrix {
  int strategy = 0, preset = 0;
  std::vector<std::vector<int>> wins, eligible;
};

struct ExperimentSummary {
  std::vector<SummaryRow> rows;  ///< planner-major, then strategy, preset
  std::vector<WinMatrix> wins;   ///< strategy-major, then preset
};

ExperimentSummary summarize_experiment(const ExperimentSpec& spec,
                                       const std::vector<JobResult>& results);

/// Output formats of `multinav compare`.
enum class CompareFormat { md, csv, json };
/// Layouts: the paper's Table 1 (robot rows, a column per (scene, planner), one table per
/// (strategy, preset)) or the many-scene summary.
enum class CompareLayout { paper_table, summary };

struct CompareOutput {
  CompareFormat format = CompareFormat::md;
  CompareLayout layout = CompareLayout::summary;
  /// Include CPU timings (false: identical runs give byte-identical output).
  bool timings = true;
};

/// The text `multinav compare` writes.
std::string format_experiment(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                              const CompareOutput& output);

}  // namespace multinav
