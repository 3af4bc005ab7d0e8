#include "coordination/studies/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

#include "coordination/result_fields.hpp"
#include "coordination/run.hpp"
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

std::string num(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

/// A paper-table cell: yes / no, a count, or a number at the field's scale and decimals.
std::string result_cell(const ResultField& field, const RunResult& run) {
  const ResultValue value = result_value(field, run);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "yes" : "no";
  if (const int* n = std::get_if<int>(&value)) return std::to_string(*n);
  return num(field.table.scale * std::get<double>(value), field.table.digits);
}

std::string strategy_label(Strategy s) {
  return std::to_string(static_cast<int>(s));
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
  return params;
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
  jobs.reserve(spec.scenes.size() * spec.planners.size() * spec.strategies.size() *
               spec.presets.size());
  for (int s = 0; s < static_cast<int>(spec.scenes.size()); ++s) {
    for (int p = 0; p < static_cast<int>(spec.planners.size()); ++p) {
      for (int g = 0; g < static_cast<int>(spec.strategies.size()); ++g) {
        for (int r = 0; r < static_cast<int>(spec.presets.size()); ++r)
          jobs.push_back({s, p, g, r});
      }
    }
  }
  return jobs;
}

void check_experiment(const ExperimentSpec& spec) {
  if (spec.scenes.empty()) throw std::invalid_argument("no scenes given");
  check_list(spec.planners, "planners");
  check_list(spec.strategies, "strategies");
  check_list(spec.presets, "presets");
  std::vector<std::unique_ptr<Planner>> planners;
  for (const std::string& name : spec.planners) {
    planners.push_back(make_planner(name, spec.planner_config));
  }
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

ExperimentRun run_experiment(const ExperimentSpec& spec, int threads,
                             const ExperimentProgress& progress, const ExperimentStop& stop) {
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads must be in [1, 256]");
  check_experiment(spec);
  // Planners are stateless and thread-safe (planners/planner.hpp): one of each serves all jobs.
  std::vector<std::unique_ptr<Planner>> planners;
  for (const std::string& name : spec.planners) {
    planners.push_back(make_planner(name, spec.planner_config));
  }
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  const int total = static_cast<int>(jobs.size());
  std::vector<JobResult> results(jobs.size());

  std::atomic<bool> stopped{false};
  std::mutex mutex;  // guards done, progress calls and the first error
  int done = 0;
  int error_index = total;
  std::exception_ptr error;
  // Jobs on the project's parallel-for (scenes/foundation/parallel.hpp); a stop request or a failed
  // job makes every job not yet begun return at once.
  auto work = [&](int i) {
    if (stop && stop()) stopped = true;
    if (stopped) return;
    try {
      const ExperimentJob& job = jobs[i];
      const ExperimentScene& s = spec.scenes[job.scene];
      const Params params = params_in_force(s.scene, s.source, spec.presets[job.preset],
                                            planners[job.planner].get(), spec.overrides);
      RunOptions options;
      options.strategy = spec.strategies[job.strategy];
      options.box2d = spec.box2d;
      options.path_every_s = 0.0;  // summaries need no paths: memory stays small
      options.record_decisions = false;
      // A stop request also ends the runs in progress, at their next interval: one long run
      // must not keep a signalled compare busy.
      options.stop = [&] { return stopped.load() || (stop && stop()); };
      RunResult run = run_scene(s.scene, params, *planners[job.planner], options);
      if (run.stopped) {
        stopped = true;
        return;
      }
      results[i] = {job, std::move(run)};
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

// ------------------------------------------------------------------------------------------------

ExperimentSummary summarize_experiment(const ExperimentSpec& spec,
                                       const std::vector<JobResult>& results) {
  const int np = static_cast<int>(spec.planners.size());
  const int ng = static_cast<int>(spec.strategies.size());
  const int nr = static_cast<int>(spec.presets.size());
  const int ns = static_cast<int>(spec.scenes.size());
  // results are in experiment_jobs order: index = ((s * np + p) * ng + g) * nr + r.
  auto at = [&](int s, int p, int g, int r) -> const JobResult& {
    return results[static_cast<std::size_t>(((s * np + p) * ng + g) * nr + r)];
  };
  if (results.size() != static_cast<std::size_t>(ns) * np * ng * nr) {
    throw std::invalid_argument("summarize_experiment: results do not match the spec");
  }
  ExperimentSummary out;
  for (int p = 0; p < np; ++p) {
    for (int g = 0; g < ng; ++g) {
      for (int r = 0; r < nr; ++r) {
        SummaryRow row;
        row.planner = p;
        row.strategy = g;
        row.preset = r;
        row.scenes = ns;
        std::vector<double> ratios;
        double travel_sum = 0.0;
        long long robots = 0;
        int free = 0, arrived = 0;
        long long robot_contacts = 0, wall_contacts = 0;
        row.min_clearance_m = std::numeric_limits<double>::infinity();
        for (int s = 0; s < ns; ++s) {
          const RunResult& j = at(s, p, g, r).run;
          row.min_clearance_m = std::min(row.min_clearance_m, j.min_clearance_m);
          free += j.collision_free ? 1 : 0;
          arrived += j.all_reached ? 1 : 0;
          robot_contacts += j.robot_contacts;
          wall_contacts += j.wall_contacts;
          row.violations += total_violations(j);
          row.planner_calls += j.planner_calls;
          row.timings.planning_cpu_s += j.planning_cpu_s;
          row.timings.physics_cpu_s += j.physics_cpu_s;
          const double ratio = travel_time_ratio(j);
          if (std::isfinite(ratio)) ratios.push_back(ratio);
          for (const RobotResult& robot : j.robots) travel_sum += robot.travel_time_s;
          robots += static_cast<long long>(j.robots.size());
        }
        row.collision_free_rate = static_cast<double>(free) / ns;
        row.all_reached_rate = static_cast<double>(arrived) / ns;
        row.robot_contacts_per_scene = static_cast<double>(robot_contacts) / ns;
        row.wall_contacts_per_scene = static_cast<double>(wall_contacts) / ns;
        row.mean_travel_time_s = robots > 0 ? travel_sum / static_cast<double>(robots) : 0.0;
        if (!ratios.empty()) {
          double sum = 0.0;
          for (double x : ratios) sum += x;
          row.mean_ratio = sum / static_cast<double>(ratios.size());
          std::sort(ratios.begin(), ratios.end());
          const std::size_t m = ratios.size() / 2;
          row.median_ratio = ratios.size() % 2 ? ratios[m] : 0.5 * (ratios[m - 1] + ratios[m]);
          row.max_ratio = ratios.back();
        }
        row.planning_cpu_per_call_s =
            row.planner_calls > 0
                ? row.timings.planning_cpu_s / static_cast<double>(row.planner_calls)
                : 0.0;
        out.rows.push_back(row);
      }
    }
  }
  for (int g = 0; g < ng; ++g) {
    for (int r = 0; r < nr; ++r) {
      WinMatrix w;
      w.strategy = g;
      w.preset = r;
      w.wins.assign(np, std::vector<int>(np, 0));
      w.eligible.assign(np, std::vector<int>(np, 0));
      for (int s = 0; s < ns; ++s) {
        for (int a = 0; a < np; ++a) {
          const RunResult& ja = at(s, a, g, r).run;
          if (!ja.collision_free || !ja.all_reached) continue;
          for (int b = 0; b < np; ++b) {
            const RunResult& jb = at(s, b, g, r).run;
            if (a == b || !jb.collision_free || !jb.all_reached) continue;
            ++w.eligible[a][b];
            if (ja.total_travel_time_s < jb.total_travel_time_s) ++w.wins[a][b];
          }
        }
      }
      out.wins.push_back(std::move(w));
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------------------
// Output

namespace {

/// A table as rows of cells; the first row is the header.
using Table = std::vector<std::vector<std::string>>;

std::string markdown(const Table& t) {
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    s += "|";
    for (const std::string& cell : t[i]) s += " " + cell + " |";
    s += "\n";
    if (i == 0) {
      s += "|";
      for (std::size_t c = 0; c < t[0].size(); ++c) s += c == 0 ? " --- |" : " ---: |";
      s += "\n";
    }
  }
  return s;
}

std::string csv_cell(const std::string& cell) {
  if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
  std::string q = "\"";
  for (char c : cell) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv(const Table& t) {
  std::string s;
  for (const auto& row : t) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) s += ',';
      s += csv_cell(row[c]);
    }
    s += "\n";
  }
  return s;
}

std::string config_label(const ExperimentSpec& spec, int g, int r) {
  return "strategy " + strategy_label(spec.strategies[g]) + ", preset " +
         std::string(preset_name(spec.presets[r]));
}

Table summary_table(const ExperimentSpec& spec, const ExperimentSummary& sum, bool timings,
                    bool machine) {
  Table t;
  std::vector<std::string> head = {"planner",
                                   "strategy",
                                   "preset",
                                   "scenes",
                                   machine ? "collision_free_rate" : "collision-free",
                                   machine ? "all_arrived_rate" : "all arrived",
                                   machine ? "robot_contacts_per_scene" : "contacts/scene",
                                   machine ? "wall_contacts_per_scene" : "wall contacts/scene",
                                   machine ? "mean_T_over_straight" : "mean T/T_line",
                                   machine ? "median_T_over_straight" : "median T/T_line",
                                   machine ? "max_T_over_straight" : "max T/T_line",
                                   machine ? "min_clearance_m" : "min clearance [m]",
                                   machine ? "mean_travel_time_s" : "mean travel time [s]",
                                   "violations"};
  if (timings) {
    head.push_back(machine ? "planning_cpu_per_call_us" : "planning CPU/call [us]");
    head.push_back(machine ? "planning_cpu_s" : "planning CPU [s]");
    head.push_back(machine ? "physics_cpu_s" : "physics CPU [s]");
  }
  t.push_back(head);
  for (const SummaryRow& row : sum.rows) {
    auto pct = [&](double x) { return machine ? num(x, 4) : num(100.0 * x, 1) + " %"; };
    std::vector<std::string> cells = {spec.planners[row.planner],
                                      strategy_label(spec.strategies[row.strategy]),
                                      std::string(preset_name(spec.presets[row.preset])),
                                      std::to_string(row.scenes),
                                      pct(row.collision_free_rate),
                                      pct(row.all_reached_rate),
                                      num(row.robot_contacts_per_scene, 3),
                                      num(row.wall_contacts_per_scene, 3),
                                      num(row.mean_ratio, 4),
                                      num(row.median_ratio, 4),
                                      num(row.max_ratio, 4),
                                      num(row.min_clearance_m, 3),
                                      num(row.mean_travel_time_s, 2),
                                      std::to_string(row.violations)};
    if (timings) {
      cells.push_back(num(1e6 * row.planning_cpu_per_call_s, 2));
      cells.push_back(num(row.timings.planning_cpu_s, 4));
      cells.push_back(num(row.timings.physics_cpu_s, 4));
    }
    t.push_back(cells);
  }
  return t;
}

Table win_table(const ExperimentSpec& spec, const WinMatrix& w) {
  Table t;
  std::vector<std::string> head = {"wins / comparable"};
  for (const std::string& p : spec.planners) head.push_back("vs " + p);
  t.push_back(head);
  for (std::size_t a = 0; a < spec.planners.size(); ++a) {
    std::vector<std::string> row = {spec.planners[a]};
    for (std::size_t b = 0; b < spec.planners.size(); ++b) {
      row.push_back(
          a == b ? "-" : std::to_string(w.wins[a][b]) + " / " + std::to_string(w.eligible[a][b]));
    }
    t.push_back(row);
  }
  return t;
}

// The paper's Table 1 for one (strategy, preset): robot rows, a column per (scene, planner).
Table paper_table(const ExperimentSpec& spec, const std::vector<JobResult>& results, int g, int r,
                  bool timings, bool machine) {
  const int np = static_cast<int>(spec.planners.size());
  const int ng = static_cast<int>(spec.strategies.size());
  const int nr = static_cast<int>(spec.presets.size());
  const int ns = static_cast<int>(spec.scenes.size());
  auto at = [&](int s, int p) -> const JobResult& {
    return results[static_cast<std::size_t>(((s * np + p) * ng + g) * nr + r)];
  };
  std::size_t rows = 0;
  for (const ExperimentScene& s : spec.scenes) rows = std::max(rows, s.scene.robots.size());
  Table t;
  std::vector<std::string> head = {"robot"};
  for (int s = 0; s < ns; ++s) {
    for (int p = 0; p < np; ++p) head.push_back(spec.scenes[s].scene.name + " " + spec.planners[p]);
  }
  t.push_back(head);
  for (std::size_t k = 0; k < rows; ++k) {
    std::vector<std::string> row = {std::to_string(k + 1)};
    for (int s = 0; s < ns; ++s) {
      for (int p = 0; p < np; ++p) {
        const std::vector<RobotResult>& robots = at(s, p).run.robots;
        if (k >= robots.size()) {
          row.push_back("");
        } else {
          // A robot that did not arrive shows the time limit, marked.
          row.push_back(num(robots[k].travel_time_s, 2) + (robots[k].reached ? ""
                                                           : machine         ? ""
                                                                             : " (not arrived)"));
        }
      }
    }
    t.push_back(row);
  }
  for (const ResultField& field : result_fields()) {
    if (!field.has(kInPaperTable) || (field.has(kTiming) && !timings)) continue;
    std::vector<std::string> row = {
        std::string(machine ? field.table.csv_label : field.table.md_label)};
    for (int s = 0; s < ns; ++s) {
      for (int p = 0; p < np; ++p) row.push_back(result_cell(field, at(s, p).run));
    }
    t.push_back(row);
  }
  return t;
}

nlohmann::json json_number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// The parameter defaults each planner of the spec declares over the presets
/// (planners/planner.hpp), for the planners that declare any: the values that ran unless a scene or
/// --param set them.
std::vector<std::pair<std::string, std::vector<ParamDefault>>> planner_defaults(
    const ExperimentSpec& spec) {
  std::vector<std::pair<std::string, std::vector<ParamDefault>>> out;
  for (const std::string& name : spec.planners) {
    std::unique_ptr<Planner> planner;
    try {
      planner = make_planner(name, spec.planner_config);
    } catch (const std::invalid_argument&) {
      continue;  // results formatted without running (tests) may name no registered planner
    }
    const std::span<const ParamDefault> defaults = planner->param_defaults();
    if (!defaults.empty()) out.emplace_back(name, std::vector(defaults.begin(), defaults.end()));
  }
  return out;
}

std::string planner_defaults_note(const ExperimentSpec& spec) {
  std::string note;
  for (const auto& [name, defaults] : planner_defaults(spec)) {
    note += note.empty() ? "Planner defaults over the preset (a scene's params and --param "
                           "override them): "
                         : "; ";
    note += name + ":";
    for (const ParamDefault& d : defaults) {
      note += " " + std::string(d.name) + "=" + std::string(d.json_value);
    }
  }
  return note.empty() ? note : note + ".\n\n";
}

std::string json_output(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                        const ExperimentSummary& sum, bool timings) {
  using nlohmann::json;
  json j;
  j["format"] = "multinav-compare/1";
  j["executor"] = spec.box2d ? "box2d" : "analytic";
  j["planners"] = spec.planners;
  json strategies = json::array(), presets = json::array(), scenes = json::array();
  for (Strategy s : spec.strategies) strategies.push_back(static_cast<int>(s));
  for (Preset p : spec.presets) presets.push_back(std::string(preset_name(p)));
  for (const ExperimentScene& s : spec.scenes) {
    scenes.push_back(
        {{"name", s.scene.name}, {"source", s.source}, {"robots", s.scene.robots.size()}});
  }
  j["strategies"] = strategies;
  j["presets"] = presets;
  j["scenes"] = scenes;
  json params = json::object();
  for (const auto& [name, value] : spec.overrides) params[name] = value;
  j["param_overrides"] = params;
  // Only when a planner declares defaults, so that other comparisons stay byte-identical.
  json declared = json::object();
  for (const auto& [name, defaults] : planner_defaults(spec)) {
    for (const ParamDefault& d : defaults) {
      declared[name][std::string(d.name)] = json::parse(d.json_value);
    }
  }
  if (!declared.empty()) j["planner_param_defaults"] = declared;
  json jobs = json::array();
  for (const JobResult& r : results) {
    json o;
    o["scene"] = r.job.scene;
    o["planner"] = spec.planners[r.job.planner];
    o["strategy"] = static_cast<int>(spec.strategies[r.job.strategy]);
    o["preset"] = std::string(preset_name(spec.presets[r.job.preset]));
    for (const ResultField& field : result_fields()) {
      if (field.has(kInCompareJob)) {
        o[std::string(job_key(field))] = result_json(field, r.run, timings);
      }
    }
    json travel = json::array(), reached = json::array();
    for (const RobotResult& robot : r.run.robots) {
      travel.push_back(robot.travel_time_s);
      reached.push_back(robot.reached);
    }
    o["travel_time_s"] = travel;
    o["reached"] = reached;
    jobs.push_back(std::move(o));
  }
  j["jobs"] = jobs;
  json rows = json::array();
  for (const SummaryRow& row : sum.rows) {
    rows.push_back(
        {{"planner", spec.planners[row.planner]},
         {"strategy", static_cast<int>(spec.strategies[row.strategy])},
         {"preset", std::string(preset_name(spec.presets[row.preset]))},
         {"scenes", row.scenes},
         {"collision_free_rate", row.collision_free_rate},
         {"all_reached_rate", row.all_reached_rate},
         {"robot_contacts_per_scene", row.robot_contacts_per_scene},
         {"wall_contacts_per_scene", row.wall_contacts_per_scene},
         {"mean_T_over_straight", row.mean_ratio},
         {"median_T_over_straight", row.median_ratio},
         {"max_T_over_straight", row.max_ratio},
         {"min_clearance_m", json_number(row.min_clearance_m)},
         {"mean_travel_time_s", row.mean_travel_time_s},
         {"violations", row.violations},
         {"planner_calls", row.planner_calls},
         {"planning_cpu_per_call_s", timings ? json(row.planning_cpu_per_call_s) : json(nullptr)}});
  }
  j["summary"] = rows;
  json wins = json::array();
  for (const WinMatrix& w : sum.wins) {
    wins.push_back({{"strategy", static_cast<int>(spec.strategies[w.strategy])},
                    {"preset", std::string(preset_name(spec.presets[w.preset]))},
                    {"wins", w.wins},
                    {"comparable", w.eligible}});
  }
  j["wins"] = wins;
  j["wins_note"] =
      "wins[a][b]: scenes where planner a's total travel time is below planner b's, counted on "
      "the comparable scenes, where both runs were collision-free and all robots arrived";
  return j.dump(1) + "\n";
}

}  // namespace

std::string format_experiment(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                              const CompareOutput& output) {
  const ExperimentSummary sum = summarize_experiment(spec, results);
  if (output.format == CompareFormat::json) return json_output(spec, results, sum, output.timings);
  const bool md = output.format == CompareFormat::md;
  std::string s;
  const char* executor = spec.box2d ? "Box2D" : "analytic model";
  if (output.layout == CompareLayout::paper_table) {
    for (int g = 0; g < static_cast<int>(spec.strategies.size()); ++g) {
      for (int r = 0; r < static_cast<int>(spec.presets.size()); ++r) {
        const Table t = paper_table(spec, results, g, r, output.timings, !md);
        if (md) {
          s += "### Travel times [s], " + config_label(spec, g, r) + " (" + executor + ")\n\n";
          s += markdown(t) + "\n" + planner_defaults_note(spec);
        } else {
          s += "# " + config_label(spec, g, r) + "\n" + csv(t);
        }
      }
    }
    return s;
  }
  const Table t = summary_table(spec, sum, output.timings, !md);
  if (!md) return csv(t);
  s += "### " + std::to_string(spec.scenes.size()) + " scenes (" + executor + ")\n\n";
  s += markdown(t) + "\n";
  s += "T/T_line: a scene's total travel time over its sum of straight-line times. Wins count "
       "scenes where the row's planner has the smaller total travel time T than the column's, "
       "out of the comparable scenes: those where both runs were collision-free and all robots "
       "arrived.\n\n";
  s += planner_defaults_note(spec);
  for (const WinMatrix& w : sum.wins) {
    s += "#### Wins on T, " + config_label(spec, w.strategy, w.preset) + "\n\n";
    s += markdown(win_table(spec, w)) + "\n";
  }
  return s;
}

}  // namespace multinav
