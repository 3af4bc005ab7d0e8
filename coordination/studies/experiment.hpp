// Experiments at scale, the first of three parts: the job list (every (scene, planner, strategy,
// preset) combination, keyed by index), the job runner and the runner over all jobs on a bounded
// thread pool (`multinav compare`). Each job is a pure function of the spec and its index
// (run_scene is deterministic) and results are placed by index, so everything but the CPU timings
// is identical for any thread count, and jobs could be handed out elsewhere and gathered by index.
// The summaries are experiment_summary.hpp, the md / csv / json text experiment_format.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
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
  /// At least one, no duplicates; an empty entry runs each planner with its own default
  /// (Planner::default_strategy: ORCA Strategy 1, the others 2).
  std::vector<std::optional<Strategy>> strategies;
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

/// The strategy each planner of the spec runs under each entry of spec.strategies, as
/// [planner][entry]: the entry's strategy, else the planner's own (strategy_in_force). Makes a
/// planner only for an empty entry; throws std::invalid_argument for an unknown one.
std::vector<std::vector<Strategy>> strategies_run(const ExperimentSpec& spec);

/// Random scenes of the paper's setting at its density (8 robots on 19.95 x 19.95 m, arena side
/// growing as sqrt(robots)): scene k (k = 0 .. count - 1) is random_scene with seed
/// derive_seed(seed, k) and the safe preset's geometry, named "random-<k>". Throws SceneError.
std::vector<ExperimentScene> random_experiment_scenes(int count, int robots, std::uint64_t seed);

/// One job: indices into the spec's lists.
struct ExperimentJob {
  int scene = 0, planner = 0, strategy = 0, preset = 0;
};
/// The job list: scene-major, then planner, strategy, preset; job_index gives a job's place in it.
std::vector<ExperimentJob> experiment_jobs(const ExperimentSpec& spec);
/// How many jobs the spec has.
std::size_t job_count(const ExperimentSpec& spec);
/// A job's index in experiment_jobs(spec): the one place the order is written.
std::size_t job_index(const ExperimentSpec& spec, const ExperimentJob& job);

/// The outcome of one job: its run's result (no paths or decisions are recorded), whose fields
/// result_fields() lists (coordination/result_fields.hpp).
struct JobResult {
  ExperimentJob job;
  RunResult run;
};

/// The parameters one run uses: the preset, then the planner's declared defaults (when given),
/// then the scene's params, then `overrides` (`--param`); checks them and validates the scene
/// against them. Unless the scene's params or `overrides` set time_limit_s, the limit follows the
/// scene (scene_time_limit_s). Throws InputError naming the override ("--param dt_s: ...") or
/// `source`.
Params params_in_force(const Scene& scene, const std::string& source, Preset preset,
                       const Planner* planner, const ParamOverrides& overrides);

/// The time limit that follows a scene [s]: max(params.time_limit_s, kTimeLimitPerStraightTime
/// times the longest straight-line time of its robots, each with its own model), at most the
/// parameter's upper limit. The paper's density (19.95 m, 8 robots: at most about 100 s each)
/// keeps params.time_limit_s (640 s).
double scene_time_limit_s(const Scene& scene, const Params& params);

/// Checks the spec before anything runs: non-empty, duplicate-free lists, known planners, every
/// scene valid under every preset with the overrides and within the run budget (estimate_run_cost;
/// std::invalid_argument naming the scene). Throws std::invalid_argument (lists,
/// planners, overrides) or SceneError (a scene, naming its source).
void check_experiment(const ExperimentSpec& spec);

/// The spec's planners, one per name in spec.planners order. Planners are stateless and
/// thread-safe (planners/planner.hpp): one of each serves all jobs. Throws std::invalid_argument
/// for an unknown name.
std::vector<std::unique_ptr<Planner>> make_experiment_planners(const ExperimentSpec& spec);

/// Runs one job of a checked spec with `planners` (make_experiment_planners). `stop` is polled
/// before every interval; a stopped run has run.stopped set and is no result.
JobResult run_experiment_job(const ExperimentSpec& spec,
                             std::span<const std::unique_ptr<Planner>> planners,
                             const ExperimentJob& job, const std::function<bool()>& stop);

/// Progress: called after each job with (jobs done, jobs total), from worker threads but never
/// concurrently.
using ExperimentProgress = std::function<void(int done, int total)>;
/// Polled before each job and before every interval of the running jobs; when it returns true no
/// further job starts and the running ones end at their next interval. May be called from several
/// worker threads at once.
using ExperimentStop = std::function<bool()>;

struct ExperimentRun {
  /// One entry per job, at its job index. When stopped, only `done` jobs have run and `complete`
  /// is false; the vector is then empty (a partial set would not be a clean sample).
  std::vector<JobResult> results;
  bool complete = false;
  int done = 0;
};

/// Runs every job with `threads` workers (in [1, 256]). Checks the spec first (check_experiment).
/// The first failing job (lowest index) rethrows its exception after the others finished.
ExperimentRun run_experiment(const ExperimentSpec& spec, int threads,
                             const ExperimentProgress& progress = {},
                             const ExperimentStop& stop = {});

}  // namespace multinav
