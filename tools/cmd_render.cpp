// `multinav render REPORT.json ...` and `multinav render-training CURVE.csv ...`: thin wrappers
// over render/render.hpp. Every argument and every output location is checked before anything is
// drawn, so a bad request exits 2 and leaves no file behind.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "render/render.hpp"
#include "scenes/file_io.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

namespace multinav::cli {
namespace {

struct RenderArgs {
  std::string report, plot, svg, frames, video;
  double fps = 10.0;
  int size = 0;
};

struct TrainingArgs {
  std::string csv, plot, svg;
  int size = 1600;
};

void run_render(const RenderArgs& a, bool size_given, bool fps_given) {
  if (a.plot.empty() && a.svg.empty() && a.frames.empty() && a.video.empty()) {
    throw UsageError("render: nothing to do; give --plot, --svg, --frames or --video");
  }
  if (fps_given && a.frames.empty() && a.video.empty()) {
    throw UsageError("render: --fps applies to --frames and --video only");
  }
  render::PlotOptions plot;
  render::FrameOptions frames;
  if (size_given) plot.size = frames.size = a.size;
  render::check_size(plot.size);
  render::check_fps(a.fps);
  frames.fps = a.fps;
  if (!a.video.empty() && render::find_program(frames.ffmpeg).empty()) {
    throw UsageError(
        "--video needs ffmpeg, which is not installed; install it with "
        "`apt-get install ffmpeg` (or write PNG frames with --frames DIR)");
  }
  // All outputs checked before the first one is drawn: writable, distinct, not the report.
  std::vector<NamedPath> outputs;
  if (!a.plot.empty()) outputs.push_back({"--plot", a.plot});
  if (!a.svg.empty()) outputs.push_back({"--svg", a.svg});
  if (!a.video.empty()) outputs.push_back({"--video", a.video});
  check_outputs(outputs, {{"report", a.report}});
  if (!a.frames.empty()) check_frames_dir(a.frames);

  const render::ReportView report = render::load_report(a.report);
  if (!a.frames.empty() || !a.video.empty()) {
    check_frame_count(report.end_time_s, render::frame_count(report, frames.fps), frames.fps,
                      a.report);
  }
  // Plot and frames appear together or not at all (a full disk leaves no partial sequence).
  StagedOutputs staged;
  long n = 0;
  try {
    if (!a.plot.empty() || !a.svg.empty()) {
      render::write_path_plot(report, plot, a.plot.empty() ? "" : staged.stage(a.plot),
                              a.svg.empty() ? "" : staged.stage(a.svg));
    }
    if (!a.frames.empty() || !a.video.empty()) {
      n = render::write_frames(report, frames,
                               a.frames.empty() ? "" : staged.stage_folder(a.frames), a.video);
    }
    staged.commit();
  } catch (const FileError& e) {
    throw FileError(staged.translate(e.what()));  // name the file the user asked for
  }
  if (!a.plot.empty()) std::printf("wrote %s\n", a.plot.c_str());
  if (!a.svg.empty()) std::printf("wrote %s\n", a.svg.c_str());
  if (!a.frames.empty() || !a.video.empty()) {
    if (!a.frames.empty()) {
      std::printf("wrote %ld frames to %s (%s fps)\n", n, a.frames.c_str(),
                  fixed(frames.fps, 2).c_str());
    }
    if (!a.video.empty()) std::printf("wrote %s (%ld frames)\n", a.video.c_str(), n);
  }
}

void run_training(const TrainingArgs& a) {
  if (a.plot.empty() && a.svg.empty()) {
    throw UsageError("render-training: nothing to do; give --plot or --svg");
  }
  render::check_size(a.size);
  std::vector<NamedPath> outputs;
  if (!a.plot.empty()) outputs.push_back({"--plot", a.plot});
  if (!a.svg.empty()) outputs.push_back({"--svg", a.svg});
  check_outputs(outputs, {{"curve", a.csv}});
  const render::TrainingCurve curve = render::load_training_csv(a.csv);
  render::PlotOptions options;
  options.size = a.size;
  render::write_training_plot(curve, options, a.plot, a.svg);
  if (!a.plot.empty()) std::printf("wrote %s\n", a.plot.c_str());
  if (!a.svg.empty()) std::printf("wrote %s\n", a.svg.c_str());
}

}  // namespace

void register_render(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a saved run report: path plot (PNG/SVG), frames, video (docs/rendering.md)");
  cmd->add_option("report", args->report, "Report JSON written by `multinav run`")->required();
  cmd->add_option("--plot", args->plot, "Path plot PNG (paths, footprints, contacts, legend)")
      ->check(file_name());
  cmd->add_option("--svg", args->svg, "The same path plot as SVG")->check(file_name());
  cmd->add_option("--frames", args->frames, "Existing folder for frame_NNNNN.png, one per 1/fps s")
      ->check(file_name());
  CLI::Option* fps =
      cmd->add_option("--fps", args->fps, "Frames per simulated second, in (0, 240] (default 10)");
  cmd->add_option("--video", args->video,
                  "Video file made by ffmpeg from the frames (e.g. out.mp4)")
      ->check(file_name());
  CLI::Option* size = cmd->add_option(
      "--size", args->size, "Image side in px, in [64, 8192] (default 1600 plot, 1024 frames)");
  cmd->callback([args, fps, size, &exit_code] {
    run_render(*args, size->count() > 0, fps->count() > 0);
    exit_code = 0;
  });

  auto targs = std::make_shared<TrainingArgs>();
  CLI::App* tcmd = app.add_subcommand(
      "render-training", "Plot a training curve CSV (generation,best_fitness,mean_fitness)");
  tcmd->add_option("curve", targs->csv, "Training curve CSV")->required();
  tcmd->add_option("--plot", targs->plot, "Convergence plot PNG")->check(file_name());
  tcmd->add_option("--svg", targs->svg, "The same plot as SVG")->check(file_name());
  tcmd->add_option("--size", targs->size, "Image side in px, in [64, 8192] (default 1600)");
  tcmd->callback([targs, &exit_code] {
    run_training(*targs);
    exit_code = 0;
  });
}

}  // namespace multinav::cli
