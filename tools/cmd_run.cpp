// multinav run: plan and move a scene's robots in Box2D, print what happened, write the report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "coordination/cost.hpp"
#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "coordination/simulation.hpp"
#include "planners/planner.hpp"
#include "render/render.hpp"
#include "render/viewer/viewer.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/run_setup.hpp"

namespace multinav::cli {
namespace {

struct RunArgs {
  std::string scene = "default";
  std::string planner;
  /// Empty: the planner's own default (Planner::default_strategy).
  std::optional<int> strategy;
  std::string preset = "safe";
  std::string report_path;
  std::string net_path;
  std::vector<std::string> params;
  double path_every_s = 0.25;
  bool analytic = false;
  bool no_timings = false;
  bool quiet = false;
  bool progress = false;
  std::string plot_path, svg_path, frames_dir;
  std::string view_path;
  double fps = 10.0;
  int size = 0;
  int threads = 0;
  std::string max_memory;
  std::uint64_t max_steps = kDefaultMaxPhysicsSteps;
};

/// The per-robot table shows this many rows at most; the report has every robot.
constexpr std::size_t kTableRobots = 20;
/// Ids of robots that did not arrive listed below a cut table, at most.
constexpr std::size_t kListedNotArrived = 20;
/// Stuck robots the summary line describes, at most, and the robots named behind each: the line
/// stays short however many robots are stuck (the report lists them all).
constexpr std::size_t kListedStuck = 4;
constexpr std::size_t kListedBehind = 3;

void print_header(const Scene& scene, const std::string& planner, Strategy strategy,
                  std::span<const ParamDefault> defaults, const RunArgs& args) {
  std::printf("scene %s: %zu robots, planner %s, strategy %d%s, preset %s\n", scene.name.c_str(),
              scene.robots.size(), planner.c_str(), static_cast<int>(strategy),
              args.strategy ? "" : " (the planner's default)", args.preset.c_str());
  if (!defaults.empty()) {
    std::string text;
    for (const ParamDefault& d : defaults) {
      text += " " + std::string(d.name) + "=" + std::string(d.json_value);
    }
    std::printf("planner defaults over the preset (scene params and --param override them):%s\n",
                text.c_str());
  }
}

/// The first kTableRobots robots, then a note naming how many more there are, which of them did
/// not arrive, and where the full table is.
void print_robot_table(const RunResult& result, const RunArgs& args) {
  std::printf("%6s %8s %10s %10s %9s %10s\n", "robot", "reached", "travel_s", "straight_s",
              "intervals", "violations");
  const std::size_t shown = std::min(result.robots.size(), kTableRobots);
  for (std::size_t i = 0; i < shown; ++i) {
    const RobotResult& r = result.robots[i];
    std::printf("%6d %8s %10.2f %10.2f %9d %10d\n", r.id, r.reached ? "yes" : "NO", r.travel_time_s,
                r.straight_line_time_s, r.intervals, r.violations);
  }
  if (shown == result.robots.size()) return;
  std::string not_arrived;
  std::size_t count = 0;
  for (std::size_t i = shown; i < result.robots.size(); ++i) {
    if (result.robots[i].reached) continue;
    if (++count <= kListedNotArrived) {
      not_arrived += (not_arrived.empty() ? "" : ", ") + std::to_string(result.robots[i].id);
    }
  }
  if (count > kListedNotArrived) not_arrived += ", ...";
  std::printf("... %zu more robots (%zu of them did not arrive%s); every robot is in %s\n",
              result.robots.size() - shown, count, count > 0 ? (": " + not_arrived).c_str() : "",
              args.report_path.empty() ? "the report (--report FILE)" : args.report_path.c_str());
}

/// "  stuck: N (ID behind IDS since T s at (X, Y); ...)", or nothing when no robot was stuck.
std::string stuck_summary(const RunResult& result) {
  if (result.stuck.empty()) return {};
  const auto id_of = [&](int index) { return std::to_string(result.robots[index].id); };
  std::string text = "  stuck: " + std::to_string(result.stuck.size()) + " (";
  for (std::size_t k = 0; k < std::min(result.stuck.size(), kListedStuck); ++k) {
    const StuckRobot& s = result.stuck[k];
    if (k > 0) text += "; ";
    text += id_of(s.robot);
    if (!s.behind.empty()) {
      text += " behind ";
      for (std::size_t b = 0; b < std::min(s.behind.size(), kListedBehind); ++b) {
        text += (b > 0 ? "," : "") + id_of(s.behind[b]);
      }
      if (s.behind.size() > kListedBehind) text += ",...";
    }
    text += " since " + fixed(s.since_s, 0) + " s at (" + fixed(s.position.x(), 1) + ", " +
            fixed(s.position.y(), 1) + ")";
  }
  if (result.stuck.size() > kListedStuck) {
    text += "; " + std::to_string(result.stuck.size() - kListedStuck) + " more in the report";
  }
  return text + ")";
}

void print_summary(const Params& params, const std::string& planner, Strategy strategy,
                   const RunResult& result) {
  const double ratio = result.straight_line_time_sum_s > 0.0
                           ? result.total_travel_time_s / result.straight_line_time_sum_s
                           : 0.0;
  std::printf(
      "collision-free: %s  contacts: %d robot-robot, %d wall  all reached: %s  T: %.2f s "
      "(%.3f x straight line)  min clearance: %s m  planning CPU: %.4f s  physics CPU: %.4f s  "
      "planner: %s, strategy %d%s\n",
      result.collision_free ? "yes" : "NO", result.robot_contacts, result.wall_contacts,
      result.all_reached ? "yes" : "NO", result.total_travel_time_s, ratio,
      std::isfinite(result.min_clearance_m) ? fixed(result.min_clearance_m, 3).c_str()
                                            : (">= " + fixed(params.d_min_m, 3)).c_str(),
      result.planning_cpu_s, result.physics_cpu_s, planner.c_str(), static_cast<int>(strategy),
      stuck_summary(result).c_str());
}

/// Progress of a run on stderr: simulated time and robots arrived, redrawn in place on a terminal
/// (after the first half second, so short runs show none), a plain line every 2 s otherwise.
/// The last line always ends with a newline.
class RunProgress {
 public:
  RunProgress(bool enabled, bool forced, double time_limit_s, std::size_t robots)
      : enabled_(enabled),
        forced_(forced),
        terminal_(stderr_is_terminal()),
        time_limit_s_(time_limit_s),
        robots_(robots),
        start_(std::chrono::steady_clock::now()) {}

  void update(const Simulation& simulation, bool last) {
    if (!enabled_) return;
    const double elapsed = seconds_since(start_);
    const bool due = terminal_ ? elapsed - printed_at_ >= 0.1 : elapsed - printed_at_ >= 2.0;
    if (!last && (!due || (!forced_ && elapsed < 0.5))) return;
    if (last && !shown_ && !forced_) return;  // a short run on a terminal: nothing was drawn
    std::size_t parked = 0;
    for (const RobotView& robot : simulation.robots()) parked += robot.phase == RobotPhase::parked;
    std::fprintf(stderr, "%st = %.1f s of %.0f s, %zu/%zu robots arrived, %.1f s%s",
                 terminal_ ? "\r" : "run: ", simulation.time_s(), time_limit_s_, parked, robots_,
                 elapsed, terminal_ && !last ? " " : "\n");
    std::fflush(stderr);
    printed_at_ = elapsed;
    shown_ = true;
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
  bool enabled_, forced_, terminal_;
  double time_limit_s_;
  std::size_t robots_;
  std::chrono::steady_clock::time_point start_;
  double printed_at_ = 0.0;
  bool shown_ = false;
};

int run_command(const RunArgs& args) {
  check_strategy_and_path_every(args.strategy, args.path_every_s);
  check_threads(args.threads);
  const Preset preset = parse_preset_arg(args.preset);
  const LoadedScene loaded = load_scene_arg(args.scene);
  const std::string planner_name = args.planner.empty() ? default_planner_name() : args.planner;
  PlannerConfig config;
  config.net_path = args.net_path;
  const std::unique_ptr<Planner> planner = make_planner(planner_name, config);
  // A --net is read and checked even when no nn planner uses it: a corrupt file is a mistake.
  if (!args.net_path.empty() && planner_name != "nn") make_planner("nn", config);
  const Params params =
      resolve_run_params(loaded, preset, parse_param_overrides(args.params), planner.get());

  // Every output checked before the run (tools/admission.hpp): writable, distinct, none of them
  // an input, and each plot's format known from its extension (--plot: PNG, SVG or PDF).
  const bool plotting = !args.plot_path.empty() || !args.svg_path.empty();
  const bool drawing = plotting || !args.frames_dir.empty();
  FileRequest files;
  if (!args.report_path.empty()) files.outputs.push_back({"--report", args.report_path});
  if (!args.plot_path.empty()) files.outputs.push_back({"--plot", args.plot_path});
  if (!args.svg_path.empty()) files.outputs.push_back({"--svg", args.svg_path});
  if (!args.view_path.empty()) files.outputs.push_back({"--view", args.view_path});
  if (!loaded.path.empty()) files.inputs.push_back({"scene", loaded.path});
  if (!args.net_path.empty()) files.inputs.push_back({"--net", args.net_path});
  files.frames_dir = args.frames_dir;
  if (!args.frames_dir.empty()) render::check_fps(args.fps);
  if (args.size != 0) render::check_size(args.size);

  // The cost, estimated from the scene and options, against the budgets (coordination/cost.hpp).
  RunRequest request;
  request.path_every_s = args.path_every_s;
  request.report = !args.report_path.empty() || drawing || !args.view_path.empty();
  if (!args.max_memory.empty()) request.limits.max_memory_bytes = parse_byte_count(args.max_memory);
  request.limits.max_physics_steps = args.max_steps;
  request.report_path = args.report_path;
  const AdmittedFiles admitted = admit_files(files);
  const render::PlotOutputs plot_out = render::plot_outputs(args.plot_path, args.svg_path);
  admit_run(loaded, params, request);

  RunOptions options;
  options.strategy = run_strategy(args.strategy, *planner);
  options.box2d = !args.analytic;
  options.path_every_s = args.path_every_s;
  options.threads = args.threads;
  // run_scene's loop, with progress between intervals.
  Simulation simulation(loaded.scene, params, *planner, options);
  RunProgress progress(!args.quiet && (args.progress || stderr_is_terminal()), args.progress,
                       params.time_limit_s, loaded.scene.robots.size());
  while (!simulation.done()) {
    simulation.step();
    progress.update(simulation, simulation.done());
  }
  const RunResult result = simulation.finish();

  // All outputs appear together or not at all (a full disk, too many frames: nothing is left).
  StagedOutputs staged;
  const ReportHeader header{planner_name, options.strategy, preset, !args.no_timings};
  const nlohmann::json report = report_to_json(loaded.scene, params, header, result);
  try {
    if (drawing || !args.view_path.empty()) {
      // Drawn from the report itself, exactly as `multinav render` would draw the saved file.
      const render::ReportView view = render::parse_report(report, loaded.source);
      if (!args.frames_dir.empty()) {
        check_frame_count(view.end_time_s, render::frame_count(view, args.fps), args.fps,
                          "--frames");
      }
      if (!args.view_path.empty()) viewer::write_viewer(view, staged.stage(args.view_path));
      if (plotting) {
        render::PlotOptions plot;
        if (args.size != 0) plot.size = args.size;
        render::write_path_plot(view, plot, stage_plots(staged, plot_out));
      }
      if (!args.frames_dir.empty()) {
        render::FrameOptions frames;
        frames.fps = args.fps;
        if (args.size != 0) frames.size = args.size;
        render::write_frames(view, frames, staged.stage_folder(admitted.frames), "");
      }
    }
    if (!args.report_path.empty()) staged.write(args.report_path, report_text(report));
    staged.commit();
  } catch (const FileError& e) {
    throw FileError(staged.translate(e.what()));  // name the file the user asked for
  }
  if (!args.quiet) {
    print_header(loaded.scene, planner_name, options.strategy, planner->param_defaults(), args);
    print_robot_table(result, args);
  }
  print_summary(params, planner_name, options.strategy, result);
  return result.collision_free && result.all_reached ? 0 : 1;
}

}  // namespace

void register_run(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a scene: plan, move in Box2D, report contacts (exit 0: all arrived, no contact, robot "
      "or wall)");
  run->add_option("scene", args->scene,
                  "Scene file, or a built-in scene name (default: the built-in default scene)");
  run->add_option(
      "--planner", args->planner, "Planner: " + [] {
        std::string s;
        for (const auto& n : planner_names()) s += (s.empty() ? "" : "|") + n;
        return s;
      }() + " (default: the best available)");
  run->add_option("--strategy", args->strategy,
                  "Coordination strategy: 1 or 2 (default: the planner's own, docs/planners.md)");
  run->add_option("--preset", args->preset, "Parameter preset: safe (default) or paper");
  run->add_option("--report", args->report_path, "Write the report JSON here")->check(file_name());
  run->add_option("--net", args->net_path,
                  "Network file for --planner nn (read and checked with any planner)")
      ->check(file_name());
  run->add_option("--param", args->params,
                  "Override a parameter, NAME=VALUE (repeatable; overrides preset and scene)");
  run->add_option("--path-every", args->path_every_s,
                  "Spacing of report path samples [s], in " +
                      range_text(0, RunOptions::kMaxPathEveryS) + " (0: no paths)");
  run->add_flag("--analytic", args->analytic,
                "Planner-level model instead of Box2D (no physics verification)");
  run->add_flag("--no-timings", args->no_timings,
                "Write CPU times as null, so identical runs give byte-identical reports");
  add_threads_option(run, args->threads, "Threads for planning and Box2D's sub-steps");
  run->add_flag("--quiet", args->quiet,
                "Print only the summary line (no per-robot table, no progress)");
  run->add_flag("--progress", args->progress,
                "Show progress on stderr even when it is not a terminal (default: on a terminal, "
                "for runs longer than half a second)");
  run->add_option("--plot", args->plot_path,
                  "Also draw the path plot here (PNG; SVG or PDF by extension)")
      ->check(file_name());
  run->add_option("--svg", args->svg_path, "Also draw the path plot as SVG here")
      ->check(file_name());
  run->add_option("--view", args->view_path,
                  "Also write the interactive HTML viewer here (docs/viewer.md)")
      ->check(file_name());
  run->add_option("--frames", args->frames_dir,
                  "Also render frames into this folder (created if missing)")
      ->check(file_name());
  run->add_option("--fps", args->fps, "Frames per simulated second for --frames (default 10)");
  run->add_option("--size", args->size, "Image size [px] (default 1600 plot, 1024 frames)");
  run->add_option("--max-memory", args->max_memory,
                  "Memory budget of the estimate made before the run, e.g. 8G (default 4G)")
      ->check(byte_count());
  run->add_option("--max-steps", args->max_steps,
                  "Budget of physics steps (time_limit_s * physics_hz; default 10000000)")
      ->check(count_text());
  run->callback([args, &exit_code] { exit_code = run_command(*args); });
}

}  // namespace multinav::cli
