// multinav compare: run scenes x planners x strategies x presets in parallel and print the paper's
// Table 1 layout (a handful of scenes) or the many-scene summary with pairwise wins. The work is
// in coordination/studies/experiment; this file parses options, shows progress and writes the
// output.
//
// Exit status: 0 done (whatever the runs' outcomes: compare measures, it does not judge); 2 bad
// options or input (nothing written); 130 / 143 stopped by SIGINT / SIGTERM: the runs in progress
// end at their next interval, no new job starts, and nothing is written (a summary of a partial set
// would look like a clean sample of fewer scenes).
#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "coordination/studies/experiment_format.hpp"
#include "coordination/studies/experiment_ranks.hpp"
#include "coordination/studies/rank_group.hpp"
#include "planners/planner.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/parallel.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/run_setup.hpp"

namespace multinav::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> scenes;
  int random = 0;
  int robots = 8;
  std::uint64_t seed = 1;
  std::vector<std::string> planners = {"nn", "pfm", "straight"};
  std::vector<std::string> strategies = {"default"};
  std::vector<std::string> presets = {"safe"};
  std::string format = "md";
  std::string table = "auto";
  std::string out;
  std::string net_path;
  std::vector<std::string> params;
  int threads = 0;
  std::string max_memory;
  std::uint64_t max_steps = kDefaultMaxPhysicsSteps;
  bool analytic = false;
  bool no_timings = false;
  bool quiet = false;
};

/// Scenes at most this many get the paper's Table 1 layout under --table auto.
constexpr std::size_t kPaperTableMaxScenes = 8;

/// The value `text` names among `choices`, for option `flag`.
template <typename T>
T parse_choice(const std::string& flag, const std::string& text,
               std::initializer_list<std::pair<std::string_view, T>> choices) {
  std::string allowed;
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  }
  throw UsageError(flag + " " + text + ": allowed values are " + allowed);
}

class Progress {
 public:
  Progress(bool enabled, int total)
      : enabled_(enabled),
        terminal_(stderr_is_terminal()),
        total_(total),
        start_(std::chrono::steady_clock::now()) {}
  void update(int done) {
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double left = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
      std::fprintf(stderr, "\r[%s%s] %d/%d runs, %.1f s, ~%.0f s left ",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   done, total_, elapsed, left);
      line_open_ = done != total_;
      if (!line_open_) std::fputc('\n', stderr);
    } else {
      // Plain lines when not a terminal: about every 10 %, and at the end.
      const int step = std::max(1, total_ / 10);
      if (done % step == 0 || done == total_) {
        std::fprintf(stderr, "compare: %d/%d runs, %.1f s\n", done, total_, elapsed);
      }
    }
  }
  /// Ends a line redrawn in place, so that what follows (an error, a stop) starts on its own.
  void end_line() {
    if (line_open_) std::fputc('\n', stderr);
    line_open_ = false;
  }
  ~Progress() { end_line(); }

 private:
  bool enabled_, terminal_, line_open_ = false;
  int total_;
  std::chrono::steady_clock::time_point start_;
};

int compare_command(const CompareArgs& args) {
  ExperimentSpec spec;
  for (const std::string& arg : args.scenes) {
    LoadedScene loaded = load_scene_arg(arg);
    spec.scenes.push_back({std::move(loaded.scene), loaded.source});
  }
  if (args.random < 0) throw UsageError("--random: must be >= 1");
  if (args.random > 0) {
    if (args.robots < 1 || static_cast<std::size_t>(args.robots) > kMaxRobots) {
      throw UsageError("--robots " + std::to_string(args.robots) + ": must be in [1, " +
                       std::to_string(kMaxRobots) + "]");
    }
    for (ExperimentScene& s : random_experiment_scenes(args.random, args.robots, args.seed)) {
      spec.scenes.push_back(std::move(s));
    }
  }
  if (spec.scenes.empty()) throw UsageError("no scenes: give scene files or names, or --random N");
  spec.planners = args.planners;
  for (const std::string& s : args.strategies) {
    spec.strategies.push_back(parse_choice<std::optional<Strategy>>(
        "--strategies", s,
        {{"default", std::nullopt}, {"1", Strategy::one}, {"2", Strategy::two}}));
  }
  for (const std::string& p : args.presets) {
    const auto preset = parse_preset(p);
    if (!preset) throw UsageError("--presets " + p + ": unknown preset (allowed: safe, paper)");
    spec.presets.push_back(*preset);
  }
  spec.overrides = parse_param_overrides(args.params);
  spec.planner_config.net_path = args.net_path;
  spec.box2d = !args.analytic;
  if (!args.max_memory.empty()) spec.budget.max_memory_bytes = parse_byte_count(args.max_memory);
  spec.budget.max_physics_steps = args.max_steps;

  CompareOutput output;
  output.format = parse_choice<CompareFormat>(
      "--format", args.format,
      {{"md", CompareFormat::md}, {"csv", CompareFormat::csv}, {"json", CompareFormat::json}});
  // auto: the paper's layout for a handful of scenes, the summary for more.
  const auto layout =
      parse_choice<std::optional<CompareLayout>>("--table", args.table,
                                                 {{"auto", std::nullopt},
                                                  {"paper", CompareLayout::paper_table},
                                                  {"summary", CompareLayout::summary}});
  output.layout =
      layout.value_or(spec.scenes.size() <= kPaperTableMaxScenes ? CompareLayout::paper_table
                                                                 : CompareLayout::summary);
  output.timings = !args.no_timings;
  check_threads(args.threads);
  const int threads = resolve_threads(args.threads);

  // Everything is checked before the first run: a typo fails now, not after an hour.
  check_experiment(spec);
  if (!args.out.empty()) {
    std::vector<NamedPath> inputs;
    for (std::size_t k = 0; k < args.scenes.size(); ++k) {
      if (spec.scenes[k].source == args.scenes[k]) inputs.push_back({"scene", args.scenes[k]});
    }
    if (!args.net_path.empty()) inputs.push_back({"--net", args.net_path});
    check_outputs({{"--out", args.out}}, inputs);
  }
  // The ranks of an MPI job share the jobs; rank 0 alone shows progress and writes. Made once
  // the input is checked: bad input ends every rank the same way before any MPI call.
  const std::unique_ptr<RankGroup> group = make_rank_group();
  if (!args.out.empty() && group->leader()) sweep_temp_files(args.out);

  const StopOnSignals signals;
  const int total = static_cast<int>(job_count(spec));
  Progress progress(!args.quiet && group->leader(), total);
  const ExperimentRun run = run_experiment_shared(
      spec, threads, *group, [&](int done, int) { progress.update(done); },
      [] { return StopOnSignals::stop_requested(); });
  if (!run.complete) {
    const int sig = StopOnSignals::signal_number();
    if (group->leader()) {
      progress.end_line();
      std::fprintf(stderr, "multinav: stopped by signal %d after %d of %d runs; nothing written\n",
                   sig, run.done, total);
    }
    return 128 + sig;
  }
  group->leader_does([&] {
    const std::string text = format_experiment(spec, run.results, output);
    if (args.out.empty()) {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
      write_file_atomic(args.out, text);
      std::printf("wrote %s (%d runs)\n", args.out.c_str(), total);
    }
    std::fflush(stdout);
  });
  return 0;
}

}  // namespace

void register_compare(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run scenes x planners x strategies x presets and tabulate travel times");
  cmd->add_option("scenes", args->scenes, "Scene files or built-in scene names");
  cmd->add_option("--random", args->random,
                  "Add N random scenes at the paper's density; scene k uses seed "
                  "derive_seed(--seed, k), k = 0..N-1");
  cmd->add_option("--robots", args->robots, "Robots per random scene (default 8)");
  cmd->add_option("--seed", args->seed, "Base seed of the random scenes (default 1)")
      ->check(seed_text());
  cmd->add_option("--planners", args->planners,
                  "Comma-separated planners (default nn,pfm,straight)")
      ->allow_extra_args(false)
      ->delimiter(',');
  cmd->add_option("--strategies", args->strategies,
                  "Comma-separated strategies: 1, 2, default (each planner's own, "
                  "docs/planners.md; the default)")
      ->allow_extra_args(false)
      ->delimiter(',');
  cmd->add_option("--presets", args->presets,
                  "Comma-separated presets, safe and/or paper (default safe)")
      ->allow_extra_args(false)
      ->delimiter(',');
  cmd->add_option("--format", args->format, "Output format: md (default), csv or json");
  cmd->add_option("--table", args->table,
                  "Layout: auto (default: paper for <= 8 scenes, else summary), paper, summary");
  cmd->add_option("--out", args->out, "Write the output here (atomically) instead of stdout")
      ->check(file_name());
  add_threads_option(cmd, args->threads, "Worker threads");
  cmd->add_option("--net", args->net_path,
                  "Network file for the nn planner (read and checked with any planner)")
      ->check(file_name());
  cmd->add_option("--param", args->params,
                  "Override a parameter in every run, NAME=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--max-memory", args->max_memory,
                  "Memory budget of each run's estimate, e.g. 8G (default 4G)")
      ->check(byte_count());
  cmd->add_option("--max-steps", args->max_steps,
                  "Budget of physics steps of each run (default 10000000)")
      ->check(count_text());
  cmd->add_flag("--analytic", args->analytic, "Planner-level model instead of Box2D");
  cmd->add_flag("--no-timings", args->no_timings,
                "Leave CPU timings out, so identical comparisons give byte-identical output");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &exit_code] { exit_code = compare_command(*args); });
}

}  // namespace multinav::cli
