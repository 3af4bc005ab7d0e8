// multinav run: plan and move a scene's robots in Box2D, print what happened, write the report.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "coordination/cost.hpp"
#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "render/render.hpp"
#include "render/viewer/viewer.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/run_setup.hpp"

namespace multinav::cli {
namespace {

struct RunArgs {
  std::string scene = "default";
  std::string planner;
  int strategy = 2;
  std::string preset = "safe";
  std::string report_path;
  std::string net_path;
  std::vector<std::string> params;
  double path_every_s = 0.25;
  bool analytic = false;
  bool no_timings = false;
  bool quiet = false;
  std::string plot_path, svg_path, frames_dir;
  std::string view_path;
  double fps = 10.0;
  int size = 0;
  int threads = 0;
  std::string max_memory;
  std::uint64_t max_steps = kDefaultMaxPhysicsSteps;
};

void print_table(const Scene& scene, const Params& params, const RunResult& result,
                 const std::string& planner, std::span<const ParamDefault> defaults,
                 const RunArgs& args) {
  std::printf("scene %s: %zu robots, planner %s, strategy %d, preset %s\n", scene.name.c_str(),
              scene.robots.size(), planner.c_str(), args.strategy, args.preset.c_str());
  if (!defaults.empty()) {
    std::string text;
    for (const ParamDefault& d : defaults) {
      text += " " + std::string(d.name) + "=" + std::string(d.json_value);
    }
    std::printf("planner defaults over the preset (scene params and --param override them):%s\n",
                text.c_str());
  }
  std::printf("%6s %8s %10s %10s %9s %10s\n", "robot", "reached", "travel_s", "straight_s",
              "intervals", "violations");
  for (const RobotResult& r : result.robots) {
    std::printf("%6d %8s %10.2f %10.2f %9d %10d\n", r.id, r.reached ? "yes" : "NO", r.travel_time_s,
                r.straight_line_time_s, r.intervals, r.violations);
  }
  const double ratio = result.straight_line_time_sum_s > 0.0
                           ? result.total_travel_time_s / result.straight_line_time_sum_s
                           : 0.0;
  std::printf(
      "collision-free: %s  contacts: %d robot-robot, %d wall  all reached: %s  T: %.2f s "
      "(%.3f x straight line)  min clearance: %s m  planning CPU: %.4f s  physics CPU: %.4f s\n",
      result.collision_free ? "yes" : "NO", result.robot_contacts, result.wall_contacts,
      result.all_reached ? "yes" : "NO", result.total_travel_time_s, ratio,
      std::isfinite(result.min_clearance_m) ? fixed(result.min_clearance_m, 3).c_str()
                                            : (">= " + fixed(params.d_min_m, 3)).c_str(),
      result.planning_cpu_s, result.physics_cpu_s);
}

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

  // Every output checked before the run: writable, distinct, none of them an input, and each
  // plot's format known from its extension (--plot: PNG, SVG or PDF).
  const bool plotting = !args.plot_path.empty() || !args.svg_path.empty();
  const bool drawing = plotting || !args.frames_dir.empty();
  std::vector<NamedPath> outputs, inputs;
  if (!args.report_path.empty()) outputs.push_back({"--report", args.report_path});
  if (!args.plot_path.empty()) outputs.push_back({"--plot", args.plot_path});
  if (!args.svg_path.empty()) outputs.push_back({"--svg", args.svg_path});
  if (!args.view_path.empty()) outputs.push_back({"--view", args.view_path});
  if (loaded.source == args.scene) inputs.push_back({"scene", args.scene});
  if (!args.net_path.empty()) inputs.push_back({"--net", args.net_path});
  check_outputs(outputs, inputs);
  const render::PlotOutputs plot_out = render::plot_outputs(args.plot_path, args.svg_path);
  bool create_frames_dir = false;
  if (!args.frames_dir.empty()) {
    create_frames_dir = render::check_frame_folder(args.frames_dir);
    render::check_fps(args.fps);
  }
  if (args.size != 0) render::check_size(args.size);

  // The cost, estimated from the scene and options, against the budgets (coordination/cost.hpp).
  const bool report_needed = !args.report_path.empty() || drawing || !args.view_path.empty();
  RunCostOptions cost_options;
  cost_options.path_every_s = args.path_every_s;
  cost_options.report = report_needed;
  const RunCost cost = estimate_run_cost(loaded.scene, params, cost_options);
  RunBudget budget;
  if (!args.max_memory.empty()) budget.max_memory_bytes = parse_byte_count(args.max_memory);
  budget.max_physics_steps = args.max_steps;
  if (report_needed) budget.max_report_bytes = render::kMaxInputBytes;
  const std::string over = check_run_cost(cost, budget);
  if (!over.empty()) throw UsageError(loaded.source + ": " + over);
  if (!args.report_path.empty() && cost.report_bytes > free_bytes(args.report_path)) {
    throw FileError(args.report_path + ": the report could reach " +
                    format_bytes(cost.report_bytes) + " but only " +
                    format_bytes(free_bytes(args.report_path)) + " are free there");
  }
  for (const NamedPath& out : outputs) sweep_temp_files(out.path);
  if (!args.frames_dir.empty() && !create_frames_dir) {
    sweep_temp_files(staged_folder_prefix(args.frames_dir));
  }

  RunOptions options;
  options.strategy = args.strategy == 1 ? Strategy::one : Strategy::two;
  options.box2d = !args.analytic;
  options.path_every_s = args.path_every_s;
  options.threads = args.threads;
  const RunResult result = run_scene(loaded.scene, params, *planner, options);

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
        if (create_frames_dir) std::filesystem::create_directory(args.frames_dir);
        render::write_frames(view, frames, staged.stage_folder(args.frames_dir), "");
      }
    }
    if (!args.report_path.empty()) staged.write(args.report_path, report_text(report));
    staged.commit();
  } catch (const FileError& e) {
    std::error_code ignored;  // a frame folder made for this run goes too (only if still empty)
    if (create_frames_dir) std::filesystem::remove(args.frames_dir, ignored);
    throw FileError(staged.translate(e.what()));  // name the file the user asked for
  }
  if (!args.quiet)
    print_table(loaded.scene, params, result, planner_name, planner->param_defaults(), args);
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
  run->add_option("--strategy", args->strategy, "Coordination strategy: 1 or 2 (default 2)");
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
  run->add_flag("--quiet", args->quiet, "Print nothing (exit status and report only)");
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
                  "Budget of physics steps (time_limit_s * physics_hz; default 10000000)");
  run->callback([args, &exit_code] { exit_code = run_command(*args); });
}

}  // namespace multinav::cli
