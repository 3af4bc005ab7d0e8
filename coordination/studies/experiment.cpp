#include "coordination/studies/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

#include "coordination/run.hpp"
#include "engine/trajectory.hpp"
#include "scenes/foundation/parallel.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

template <class T>
void check_list(const std::vector<T>& list, const char* what) {
  if (list.empty()) throw std::invalid_argument(std::string("no ") + what + " given");
  const std::set<T> unique(list.begin(), list.end());
  if (unique.size() != list.size()) {
    throw std::invalid_argument(std::string(what) + ": the list repeats an entry");
  }
}

}  // namespace

Params params_in_force(const Scene& scene, const std::string& source, Preset preset,
                       const Planner* planner, const ParamOverrides& overrides) {
  const std::string defaults_name =
      "preset " + std::string(preset_name(preset)) +
      (planner ? ", planner " + std::string(planner->name()) : std::string());
  Params params = resolve_params(
      scene, planner ? planner_preset_params(preset, *planner) : preset_params(preset),
      defaults_name, source);
  for (const auto& [name, value] : overrides) {
    const std::string problem = apply_param(params, name, value);
    if (!problem.empty()) throw InputError("--param " + name, "", problem);
  }
  const std::string problem = check_params(params);
  if (!problem.empty()) {
    const std::string given = defaults_name + (overrides.empty() ? "" : ", --param");
    throw InputError(source, "parameters in force (" + given + ")", problem);
  }
  validate_scene(scene, params, source);
  const bool limit_given = (scene.params.is_object() && scene.params.contains("time_limit_s")) ||
                           std::any_of(overrides.begin(), overrides.end(),
                                       [](const auto& o) { return o.first == "time_limit_s"; });
  if (!limit_given) params.time_limit_s = scene_time_limit_s(scene, params);
  return params;
}

double scene_time_limit_s(const Scene& scene, const Params& params) {
  const std::vector<RobotModel> models = robot_models(scene, params, scene.name);
  double longest_s = 0.0;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    longest_s =
        std::max(longest_s, straight_line_time((r.goal - r.start).norm(), r.speed, models[i]));
  }
  return std::min(std::max(params.time_limit_s, kTimeLimitPerStraightTime * longest_s),
                  kMaxTimeLimitS);
}

std::vector<ExperimentScene> random_experiment_scenes(int count, int robots, std::uint64_t seed) {
  if (count < 1 || count > 1000000) {
    throw std::invalid_argument("--random: scene count must be in [1, 1000000]");
  }
  const Params geometry = preset_params(Preset::safe);
  std::vector<ExperimentScene> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    RandomSceneDef def;
    def.robots = robots;
    def.seed = derive_seed(seed, static_cast<std::uint64_t>(k));
    def.arena_w = def.arena_h = 0.0;  // the paper's density
    Scene scene = random_scene(def, geometry);
    scene.name = "random-" + std::to_string(k);
    out.push_back({std::move(scene), "random scene " + std::to_string(k) + " (seed " +
                                         std::to_string(def.seed) + ")"});
  }
  return out;
}

std::vector<ExperimentJob> experiment_jobs(const ExperimentSpec& spec) {
  std::vector<ExperimentJob> jobs;
  jobs.reserve(job_count(spec));
  for (int s = 0; s < static_cast<int>(spec.scenes.size()); ++s) {
    for (int p = 0; p < static_cast<int>(spec.planners.size()); ++p) {
      for (int g = 0; g < static_cast<int>(spec.strategies.size()); ++g) {
        for (int r = 0; r < static_cast<int>(spec.presets.size()); ++r) {
          jobs.push_back({s, p, g, r});
        }
      }
    }
  }
  return jobs;
}

std::size_t job_count(const ExperimentSpec& spec) {
  return spec.scenes.size() * spec.planners.size() * spec.strategies.size() * spec.presets.size();
}

std::size_t job_index(const ExperimentSpec& spec, const ExperimentJob& job) {
  const std::size_t np = spec.planners.size(), ng = spec.strategies.size();
  const std::size_t nr = spec.presets.size();
  return ((static_cast<std::size_t>(job.scene) * np + static_cast<std::size_t>(job.planner)) * ng +
          static_cast<std::size_t>(job.strategy)) *
             nr +
         static_cast<std::size_t>(job.preset);
}

std::vector<std::unique_ptr<Planner>> make_experiment_planners(const ExperimentSpec& spec) {
  std::vector<std::unique_ptr<Planner>> planners;
  for (const std::string& name : spec.planners) {
    planners.push_back(make_planner(name, spec.planner_config));
  }
  return planners;
}

std::vector<std::vector<Strategy>> strategies_run(const ExperimentSpec& spec) {
  std::vector<std::vector<Strategy>> ran;
  for (const std::string& name : spec.planners) {
    std::vector<Strategy>& row = ran.emplace_back();
    std::unique_ptr<Planner> planner;  // made once, for the first entry that needs it
    for (const std::optional<Strategy>& entry : spec.strategies) {
      if (!entry && !planner) planner = make_planner(name, spec.planner_config);
      row.push_back(entry ? *entry : strategy_in_force(entry, *planner));
    }
  }
  return ran;
}

void check_experiment(const ExperimentSpec& spec) {
  if (spec.scenes.empty()) throw std::invalid_argument("no scenes given");
  check_list(spec.planners, "planners");
  check_list(spec.strategies, "strategies");
  check_list(spec.presets, "presets");
  const std::vector<std::unique_ptr<Planner>> planners = make_experiment_planners(spec);
  // A network file is read and checked even when no nn planner uses it: a corrupt one is a mistake.
  if (!spec.planner_config.net_path.empty()) make_planner("nn", spec.planner_config);
  for (const ExperimentScene& s : spec.scenes) {
    for (const std::unique_ptr<Planner>& planner : planners) {
      for (Preset preset : spec.presets) {
        const Params params =
            params_in_force(s.scene, s.source, preset, planner.get(), spec.overrides);
        RunCostOptions cost;
        cost.path_every_s = 0.0;  // as the jobs run
        cost.report = false;
        cost.decisions = false;
        const std::string over =
            check_run_cost(estimate_run_cost(s.scene, params, cost), spec.budget);
        if (!over.empty()) {
          throw std::invalid_argument(s.source + " (preset " + std::string(preset_name(preset)) +
                                      "): " + over);
        }
      }
    }
  }
}

JobResult run_experiment_job(const ExperimentSpec& spec,
                             std::span<const std::unique_ptr<Planner>> planners,
                             const ExperimentJob& job, const std::function<bool()>& stop) {
  const ExperimentScene& s = spec.scenes[job.scene];
  const Planner& planner = *planners[job.planner];
  const Params params =
      params_in_force(s.scene, s.source, spec.presets[job.preset], &planner, spec.overrides);
  RunOptions options;
  options.strategy = strategy_in_force(spec.strategies[job.strategy], planner);
  options.box2d = spec.box2d;
  options.path_every_s = 0.0;  // summaries need no paths: memory stays small
  options.record_decisions = false;
  options.stop = stop;
  return {job, run_scene(s.scene, params, planner, options)};
}

ExperimentRun run_experiment(const ExperimentSpec& spec, int threads,
                             const ExperimentProgress& progress, const ExperimentStop& stop) {
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads must be in [1, 256]");
  check_experiment(spec);
  const std::vector<std::unique_ptr<Planner>> planners = make_experiment_planners(spec);
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  const int total = static_cast<int>(jobs.size());
  std::vector<JobResult> results(jobs.size());

  std::atomic<bool> stopped{false};
  std::mutex mutex;  // guards done, progress calls and the first error
  int done = 0;
  int error_index = total;
  std::exception_ptr error;
  // A stop request also ends the runs in progress, at their next interval: one long run must not
  // keep a signalled compare busy.
  const std::function<bool()> stop_run = [&] { return stopped.load() || (stop && stop()); };
  // Jobs on the project's parallel-for (scenes/foundation/parallel.hpp); a stop request or a failed
  // job makes every job not yet begun return at once. Each result goes to its job's index.
  auto work = [&](int i) {
    if (stop && stop()) stopped = true;
    if (stopped) return;
    try {
      JobResult result = run_experiment_job(spec, planners, jobs[i], stop_run);
      if (result.run.stopped) {
        stopped = true;
        return;
      }
      results[i] = std::move(result);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (i < error_index) {
        error_index = i;
        error = std::current_exception();
      }
      stopped = true;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (progress) progress(done, total);
  };
  parallel_for(total, threads, work);
  if (error) std::rethrow_exception(error);

  ExperimentRun run;
  run.done = done;
  run.complete = done == total;
  if (run.complete) run.results = std::move(results);
  return run;
}

}  // namespace multinav
