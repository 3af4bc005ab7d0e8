// `multinav render REPORT.json ...` and `multinav render-training CURVE.csv ...`: thin wrappers
// over render/render.hpp. Every argument and every output location is checked before anything is
// drawn, so a bad request exits 2 and leaves no file behind.
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

namespace multinav::cli {
namespace {

struct RenderArgs {
  std::string report, plot, svg, pdf, frames, video;
  double fps = 10.0;
  int size = 0, width_px = 0;
  double width_in = 0.0, dpi = 0.0;
  std::string figure = "page", rings = "auto", robots, colour_by = "robot";
};

struct TrainingArgs {
  std::string csv, plot, svg;
  int size = 1600;
};

void run_render(const RenderArgs& a, bool size_given, bool fps_given) {
  if (a.plot.empty() && a.svg.empty() && a.pdf.empty() && a.frames.empty() && a.video.empty()) {
    throw UsageError("render: nothing to do; give --plot, --svg, --pdf, --frames or --video");
  }
  if (fps_given && a.frames.empty() && a.video.empty()) {
    throw UsageError("render: --fps applies to --frames and --video only");
  }
  if (size_given && a.width_px != 0) {
    throw UsageError("render: give --size or --width-px, not both");
  }
  // Every option value checked where it enters, before any file is read or written.
  render::PlotOptions plot;
  render::FrameOptions frames;
  if (size_given) frames.size = a.size;
  plot.size = size_given ? a.size : a.width_px;
  plot.width_in = a.width_in;
  plot.dpi = a.dpi;
  plot.figure = render::parse_figure_preset(a.figure);
  plot.rings = render::parse_rings(a.rings);
  plot.colour_by = render::parse_colour_by(a.colour_by);
  if (!a.robots.empty()) plot.robots = render::parse_robot_list(a.robots);
  render::resolve_figure(plot);
  render::check_size(frames.size);
  render::check_fps(a.fps);
  frames.fps = a.fps;
  if (!a.video.empty()) render::check_extension("--video", a.video, render::kVideoExtensions);
  if (!a.video.empty() && render::find_program(frames.ffmpeg).empty()) {
    throw UsageError(
        "--video needs ffmpeg, which is not installed; install it with "
        "`apt-get install ffmpeg` (or write PNG frames with --frames DIR)");
  }
  // All outputs checked before the first one is drawn (tools/admission.hpp): writable, distinct,
  // not the report, and each plot's format known from its extension.
  FileRequest files;
  if (!a.plot.empty()) files.outputs.push_back({"--plot", a.plot});
  if (!a.svg.empty()) files.outputs.push_back({"--svg", a.svg});
  if (!a.pdf.empty()) files.outputs.push_back({"--pdf", a.pdf});
  if (!a.video.empty()) files.outputs.push_back({"--video", a.video});
  files.inputs.push_back({"report", a.report});
  files.frames_dir = a.frames;
  const AdmittedFiles admitted = admit_files(files);
  const render::PlotOutputs plots = render::plot_outputs(a.plot, a.svg, a.pdf);
  if (stderr_is_terminal()) {
    frames.progress = [](long done, long total) {
      if (done == total || done % 10 == 0) {
        std::fprintf(stderr, "\rframe %ld / %ld", done, total);
        if (done == total) std::fputc('\n', stderr);
        std::fflush(stderr);
      }
    };
  }

  const render::ReportView report = render::load_report(a.report);
  if (!a.frames.empty() || !a.video.empty()) {
    check_frame_count(report.end_time_s, render::frame_count(report, frames.fps), frames.fps,
                      a.report);
  }
  // Plot and frames appear together or not at all (a full disk leaves no partial sequence).
  StagedOutputs staged;
  long n = 0;
  const bool plotting = !plots.png.empty() || !plots.svg.empty() || !plots.pdf.empty();
  if (plotting) render::check_robot_subset(report, plot);
  try {
    if (plotting) {
      render::write_path_plot(report, plot, stage_plots(staged, plots));
    }
    if (!a.frames.empty() || !a.video.empty()) {
      n = render::write_frames(
          report, frames, a.frames.empty() ? "" : staged.stage_folder(admitted.frames), a.video);
    }
    staged.commit();
  } catch (const FileError& e) {
    throw FileError(staged.translate(e.what()));  // name the file the user asked for
  }
  for (const std::string* p : {&plots.png, &plots.svg, &plots.pdf}) {
    if (!p->empty()) std::printf("wrote %s\n", p->c_str());
  }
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
  FileRequest files;
  if (!a.plot.empty()) files.outputs.push_back({"--plot", a.plot});
  if (!a.svg.empty()) files.outputs.push_back({"--svg", a.svg});
  files.inputs.push_back({"curve", a.csv});
  admit_files(files);
  static constexpr std::array<std::string_view, 1> kPng{".png"}, kSvg{".svg"};
  if (!a.plot.empty()) render::check_extension("--plot", a.plot, kPng);
  if (!a.svg.empty()) render::check_extension("--svg", a.svg, kSvg);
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
  cmd->add_option("--plot", args->plot,
                  "Path plot: PNG, or SVG / PDF when the name ends in .svg / .pdf")
      ->check(file_name());
  cmd->add_option("--svg", args->svg, "The same path plot as SVG (grouped per robot)")
      ->check(file_name());
  cmd->add_option("--pdf", args->pdf, "The same path plot as vector PDF")->check(file_name());
  cmd->add_option("--figure", args->figure,
                  "Figure preset: page (6.4 in, 250 dpi), column (3.5 in, 300 dpi), slide (10 in, "
                  "160 dpi); text sizes in points follow it (default page)");
  const std::string sizes = range_text(render::kMinSize, render::kMaxSize);
  cmd->add_option("--width-in", args->width_in,
                  "Figure width [in], in " + range_text(render::kMinWidthIn, render::kMaxWidthIn));
  cmd->add_option("--dpi", args->dpi,
                  "Resolution [px per inch], in " + range_text(render::kMinDpi, render::kMaxDpi));
  cmd->add_option("--width-px", args->width_px, "Figure width [px], in " + sizes);
  cmd->add_option("--rings", args->rings,
                  "Footprint rings: every-dt, key-moments, none, auto (every dT up to 12 robots)");
  cmd->add_option("--robots", args->robots,
                  "Robots drawn in colour, e.g. 1,4,7 or 1-20 (the others faint)");
  cmd->add_option("--colour-by,--color-by", args->colour_by,
                  "Path colour: robot, speed or time (with a colour bar)");
  cmd->add_option("--frames", args->frames,
                  "Folder for frame_NNNNN.png, one per 1/fps s (created if missing)")
      ->check(file_name());
  CLI::Option* fps = cmd->add_option(
      "--fps", args->fps,
      "Frames per simulated second, in " + range_text(0, render::kMaxFps, true) + " (default 10)");
  cmd->add_option("--video", args->video,
                  "Video file made by ffmpeg from the frames (e.g. out.mp4)")
      ->check(file_name());
  CLI::Option* size = cmd->add_option(
      "--size", args->size,
      "Plot width / frame side in px, in " + sizes + " (default 1600 plot, 1024 frames)");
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
  tcmd->add_option(
      "--size", targs->size,
      "Image side in px, in " + range_text(render::kMinSize, render::kMaxSize) + " (default 1600)");
  tcmd->callback([targs, &exit_code] {
    run_training(*targs);
    exit_code = 0;
  });
}

}  // namespace multinav::cli
