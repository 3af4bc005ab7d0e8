// multinav run: plan and move a scene's robots in Box2D, print what happened, write the report.
#include <cstdio>
#include <iostream>
#include <memory>

#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "render/render.hpp"
#include "render/viewer/viewer.hpp"
#include "scenes/file_io.hpp"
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
  if (args.strategy != 1 && args.strategy != 2) {
    throw UsageError("--strategy " + std::to_string(args.strategy) + ": allowed values are 1, 2");
  }
  if (args.threads < 0 || args.threads > 256) throw UsageError("--threads: must be in [0, 256]");
  if (!(args.path_every_s >= 0.0 && args.path_every_s <= 0.5)) {
    throw UsageError("--path-every: must be in [0, 0.5] s");
  }
  const Preset preset = parse_preset_arg(args.preset);
  const LoadedScene loaded = load_scene_arg(args.scene);
  const std::string planner_name = args.planner.empty() ? default_planner_name() : args.planner;
  PlannerConfig config;
  config.net_path = args.net_path;
  const std::unique_ptr<Planner> planner = make_planner(planner_name, config);
  const Params params =
      resolve_run_params(loaded, preset, parse_param_overrides(args.params), planner.get());
  if (!args.report_path.empty()) check_writable(args.report_path);
  // --plot writes PNG, or SVG / PDF by its extension.
  const render::PlotOutputs plot_out = render::plot_outputs(args.plot_path, args.svg_path);
  if (!args.plot_path.empty()) check_writable(args.plot_path);
  if (!args.svg_path.empty()) check_writable(args.svg_path);
  if (!args.view_path.empty()) check_writable(args.view_path);
  if (!args.frames_dir.empty()) {
    render::check_frame_folder(args.frames_dir);
    render::check_fps(args.fps);
  }
  if (args.size != 0) render::check_size(args.size);

  RunOptions options;
  options.strategy = args.strategy == 1 ? Strategy::one : Strategy::two;
  options.box2d = !args.analytic;
  options.path_every_s = args.path_every_s;
  options.threads = args.threads;
  const RunResult result = run_scene(loaded.scene, params, *planner, options);

  const ReportHeader header{planner_name, options.strategy, preset, !args.no_timings};
  const nlohmann::json report = report_to_json(loaded.scene, params, header, result);
  if (!args.report_path.empty()) write_file_atomic(args.report_path, report_text(report));
  if (!args.view_path.empty()) {
    viewer::write_viewer(render::parse_report(report, loaded.source), args.view_path);
  }
  if (!args.plot_path.empty() || !args.svg_path.empty() || !args.frames_dir.empty()) {
    // Drawn from the report itself, exactly as `multinav render` would draw the saved file.
    const render::ReportView view = render::parse_report(report, loaded.source);
    if (!args.plot_path.empty() || !args.svg_path.empty()) {
      render::PlotOptions plot;
      if (args.size != 0) plot.size = args.size;
      render::write_path_plot(view, plot, plot_out);
    }
    if (!args.frames_dir.empty()) {
      render::FrameOptions frames;
      frames.fps = args.fps;
      if (args.size != 0) frames.size = args.size;
      render::write_frames(view, frames, args.frames_dir, "");
    }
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
  run->add_option("--report", args->report_path, "Write the report JSON here");
  run->add_option("--net", args->net_path, "Network file for --planner nn");
  run->add_option("--param", args->params,
                  "Override a parameter, NAME=VALUE (repeatable; overrides preset and scene)");
  run->add_option("--path-every", args->path_every_s,
                  "Spacing of report path samples [s], in [0, 0.5] (0: no paths)");
  run->add_flag("--analytic", args->analytic,
                "Planner-level model instead of Box2D (no physics verification)");
  run->add_flag("--no-timings", args->no_timings,
                "Write CPU times as null, so identical runs give byte-identical reports");
  run->add_option("--threads", args->threads,
                  "Planning threads, in [0, 256] (0, the default: all cores; the report does not "
                  "depend on it)");
  run->add_flag("--quiet", args->quiet, "Print nothing (exit status and report only)");
  run->add_option("--plot", args->plot_path,
                  "Also draw the path plot here (PNG; SVG or PDF by extension)");
  run->add_option("--svg", args->svg_path, "Also draw the path plot as SVG here");
  run->add_option("--view", args->view_path,
                  "Also write the interactive HTML viewer here (docs/viewer.md)");
  run->add_option("--frames", args->frames_dir,
                  "Also render frames into this folder (created if missing)");
  run->add_option("--fps", args->fps, "Frames per simulated second for --frames (default 10)");
  run->add_option("--size", args->size, "Image size [px] (default 1600 plot, 1024 frames)");
  run->callback([args, &exit_code] { exit_code = run_command(*args); });
}

}  // namespace multinav::cli
