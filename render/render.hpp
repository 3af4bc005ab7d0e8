// Public interface of the render library: read a run's report (format "multinav-report/1") and
// draw it as a path plot (PNG and SVG), as a sequence of frames (PNG, optionally an ffmpeg video),
// or draw a training curve. Everything here works from the saved report alone, so any report can
// be drawn again later; the core libraries never include this header (only render/ uses OSMesa).
//
// Errors: bad input (report, CSV, options) throws RenderError (a multinav::InputError, exit 2 in
// the CLI); file problems throw multinav::FileError. Nothing is written when an error is detected
// before rendering starts: every output path is checked first and every file is written atomically.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "coordination/report_format.hpp"
#include "scenes/foundation/geometry.hpp"
#include "scenes/foundation/input_error.hpp"
#include "scenes/robot_model.hpp"

namespace multinav::render {

/// Bad input to the renderer (options, CSV, missing tool); the message says what and where.
class RenderError : public InputError {
 public:
  using InputError::InputError;
};

/// A report that does not follow "multinav-report/1"; the message names the source and the field.
/// The input error of every file (input_error.hpp), under the name render code has always used.
using ReportError = InputError;

/// Image side limits [px] and frame-rate limits [frames per simulated second].
inline constexpr int kMinSize = 64;
inline constexpr int kMaxSize = 8192;
inline constexpr double kMaxFps = 240.0;
/// Frame sequences longer than this are refused (ask for a lower --fps instead).
inline constexpr long kMaxFrames = 100000;
/// Largest |x| or |y| of a position in a report [m] (arena sides are at most 1e6 m).
inline constexpr double kMaxCoordinate = 1e9;
/// Largest time in a report [s] (sample, contact and travel times; time_limit_s is at most 1e6 s):
/// the viewer stores times as 64-bit integers of up to 1e6 units a second.
inline constexpr double kMaxReportTimeS = 1e9;
/// Largest |heading| in a report [deg]: a run writes headings in (-180, 180]; beyond 1e6 deg the
/// viewer's integer hundredths of a degree and the short-way interpolation lose the angle.
inline constexpr double kMaxHeadingDeg = 1e6;
/// Largest report or CSV file read [bytes].
inline constexpr std::size_t kMaxInputBytes = 512u << 20;

// ---------------------------------------------------------------------------------------------
// The report, validated.

struct PathSampleView {
  double t_s = 0.0;
  Vec2 pos = Vec2::Zero();
  double heading_deg = 0.0;
};

struct RobotReportView {
  int id = 0;
  Vec2 start = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  bool reached = false;
  std::optional<double> travel_time_s;
  /// The straight-line lower bound and the violation count (absent in older reports).
  std::optional<double> straight_line_time_s;
  std::optional<int> violations;
  /// The robot's own body and limits: its model keys in the report over the fleet's model.
  RobotModel model;
  /// Sorted by strictly increasing t; at least one sample.
  std::vector<PathSampleView> path;
};

struct ContactView {
  double t_s = 0.0;
  int a = 0;
  /// The other robot's id, or nullopt for the arena wall.
  std::optional<int> b;
  Vec2 point = Vec2::Zero();
};

struct DecisionView {
  int interval = 0;
  int round = 0;
  int robot = 0;
  /// The robot's most critical robot, if any.
  std::optional<int> critical;
  Role role = Role::free;
  /// The planner's inputs and the motion taken (null or absent when the report has none).
  std::optional<double> distance_m, angle_deg, deviation_deg, accel;
};

/// A robot stuck when the run ended (the report's `stuck` list, docs/report-format.md).
struct StuckView {
  int id = 0;
  Vec2 position = Vec2::Zero();
  /// Its last progress [s], within [0, end_time_s].
  double since_s = 0.0;
  /// The robots it was behind (ids of other robots in the report), each once.
  std::vector<int> behind;
};

struct ReportView {
  /// Where the report came from (file name), used in messages.
  std::string source;
  std::string scene, planner, preset;
  int strategy = 0;
  double arena_w = 0.0, arena_h = 0.0;
  double dt_s = 0.0, d_min_m = 0.0;
  /// The fleet's model: the report's params (radius_m required; the limits, absent in older
  /// reports, default to RobotModel's). Each robot's own is RobotReportView::model.
  RobotModel fleet_model;
  bool collision_free = false, all_reached = false;
  std::optional<double> total_travel_time_s, min_clearance_m;
  /// The report's end time, or the last path sample's time when the report gives null.
  double end_time_s = 0.0;
  std::vector<RobotReportView> robots;
  std::vector<ContactView> contacts;
  std::vector<DecisionView> decisions;
  /// Where and when two robots came closest (`b` always set); absent in older reports or when no
  /// two robots came within range.
  std::optional<ContactView> closest_approach;
  /// The robots stuck when the run ended, in the report's order (the scene's), each once; empty
  /// when the report has none.
  std::vector<StuckView> stuck;

  /// Index into `robots` of the robot with this id, or -1.
  int index_of(int id) const;
  /// Robot id -> index into `robots`, filled by parse_report (drawing code asks per decision).
  std::unordered_map<int, int> index_by_id;
};

/// Validates a parsed report. Throws ReportError naming `source` and the offending field (missing
/// key, wrong type, non-finite number, unknown robot id in contacts or decisions, ...).
ReportView parse_report(const nlohmann::json& report, const std::string& source);

/// Reads a report file (FileError when unreadable) and parses it (ReportError for invalid JSON or
/// a report of the wrong format).
ReportView load_report(const std::string& path);

/// A robot's interpolated state at time t (before the first sample: the first sample; after the
/// last: the last position, where it stays).
PathSampleView sample_at(const RobotReportView& robot, double t_s);

// ---------------------------------------------------------------------------------------------
// Outputs.

/// Figure presets: a physical width, a resolution and text sizes in points that are legible at
/// that size (the table is in path_plot.cpp, figure_preset()).
enum class FigurePreset { page, column, slide };
/// Footprint rings on the path plot: at every interval boundary, only at key moments (contacts,
/// closest approach, where robots that did not arrive stopped), none, or automatic (every dT up
/// to kCrowdRobots robots drawn in colour, key moments beyond).
enum class Rings { automatic, none, every_dt, key_moments };
/// What a path's colour shows: the robot (a palette), its speed or the time (a colour scale with
/// a colour bar).
enum class ColourBy { robot, speed, time };

/// Limits of the figure options (checked once, by check_plot_options).
inline constexpr double kMinWidthIn = 1.0, kMaxWidthIn = 40.0;
inline constexpr double kMinDpi = 30.0, kMaxDpi = 1200.0;
/// Up to this many robots in colour: each its own colour and legend entry, rings every dT.
inline constexpr std::size_t kCrowdRobots = 12;
/// Most ids a --robots list may name.
inline constexpr std::size_t kMaxRobotList = 1000000;

struct PlotOptions {
  /// Image width [px], in [kMinSize, kMaxSize]; 0 = width_in * dpi. The height follows the
  /// arena's aspect ratio and the text (at most kMaxSize).
  int size = 0;
  FigurePreset figure = FigurePreset::page;
  /// Physical width [in], in [kMinWidthIn, kMaxWidthIn]; 0 = the preset's (or size / dpi).
  double width_in = 0.0;
  /// Resolution [px per inch], in [kMinDpi, kMaxDpi]; 0 = the preset's (or size / width_in).
  double dpi = 0.0;
  Rings rings = Rings::automatic;
  /// Robot ids drawn in colour, with legend entries; the others faint. Empty = all.
  std::vector<int> robots;
  ColourBy colour_by = ColourBy::robot;
  /// TrueType font; empty = DejaVu Sans in the usual system locations.
  std::string font_path;
};

/// A figure size resolved from PlotOptions: pixels, physical size and text sizes.
struct FigureSize {
  int width_px = 1600;
  double width_in = 6.4, dpi = 250.0;
  /// Text sizes [pt] and the base line width [pt] of the preset.
  double tick_pt = 8, label_pt = 9, title_pt = 10, legend_pt = 8, line_pt = 0.29;
  float px_per_pt() const { return static_cast<float>(dpi / 72.0); }
};

/// Resolves and validates the figure options: throws RenderError naming the option
/// (--width-px, --width-in, --dpi) when a value or the resulting width is out of range.
FigureSize resolve_figure(const PlotOptions& options);
/// Parses "column", "page", "slide" / "none", "every-dt", "key-moments" / "robot", "speed",
/// "time" / "1,4,7" or "1-20" (ids and ranges, comma-separated); RenderError otherwise.
FigurePreset parse_figure_preset(const std::string& text);
Rings parse_rings(const std::string& text);
ColourBy parse_colour_by(const std::string& text);
std::vector<int> parse_robot_list(const std::string& text);
/// Throws RenderError when an id in options.robots is not in the report.
void check_robot_subset(const ReportView& report, const PlotOptions& options);

/// The extensions (lower case) that choose a path plot's format, and those of the video containers
/// ffmpeg is asked for. An output whose name ends otherwise (any case) is refused before any work.
inline constexpr std::array<std::string_view, 3> kPlotExtensions{".png", ".svg", ".pdf"};
inline constexpr std::array<std::string_view, 6> kVideoExtensions{".mp4", ".m4v",  ".mov",
                                                                  ".mkv", ".webm", ".avi"};

/// `path`'s extension in lower case (".png"), empty for none.
std::string lower_extension(const std::string& path);
/// Throws RenderError naming `option`, `path` and the supported extensions unless `path` ends in
/// one of `extensions` (any case).
void check_extension(std::string_view option, const std::string& path,
                     std::span<const std::string_view> extensions);

/// Where a path plot goes: any of the three may be empty, not all.
struct PlotOutputs {
  std::string png, svg, pdf;
};

struct FrameOptions {
  int size = 1024;
  /// Frames per simulated second, in (0, kMaxFps].
  double fps = 10.0;
  std::string font_path;
  /// The ffmpeg program (a name looked up in PATH, or a path) used for video output.
  std::string ffmpeg = "ffmpeg";
  /// Called after each frame with (frames done, frame count); empty = silent.
  std::function<void(long, long)> progress;
};

/// Throws RenderError unless the size / fps is in range. Called by the write_* functions too.
void check_size(int size);
void check_fps(double fps);

/// Draws the path plot (Figure 2 of the paper): arena with a 1 m grid, every robot's path, start
/// and goal markers, footprints, contacts, legend, title. Writes a PNG, an SVG (grouped per robot)
/// and/or a vector PDF (cairo) of the same display list.
void write_path_plot(const ReportView& report, const PlotOptions& options,
                     const PlotOutputs& outputs);
/// The same, PNG and/or SVG only (either may be empty, not both).
void write_path_plot(const ReportView& report, const PlotOptions& options,
                     const std::string& png_path, const std::string& svg_path);

/// Renders one frame per 1/fps simulated seconds from t = 0 to the report's end time. Writes each
/// frame as `frames_dir`/frame_NNNNN.png (if `frames_dir` is not empty) and/or pipes them to ffmpeg
/// to make `video_path` (if not empty). ffmpeg's presence, the folders and the frame count are
/// checked before anything is drawn; a missing frame folder is created (its parent must exist)
/// just before the first frame is written. Returns the number of frames.
long write_frames(const ReportView& report, const FrameOptions& options,
                  const std::string& frames_dir, const std::string& video_path);

/// Outputs for a `--plot` file (PNG, SVG or PDF by its extension), an `--svg` and a `--pdf` file
/// (any may be empty). Throws RenderError for another extension or two outputs of one format.
PlotOutputs plot_outputs(const std::string& plot, const std::string& svg,
                         const std::string& pdf = {});
/// Checks a frame folder: an existing writable folder (false), or one that can be created in an
/// existing writable parent (true). Throws FileError otherwise.
bool check_frame_folder(const std::string& frames_dir);

/// Frame files are named kFrameNamePrefix + digits + kFrameNameSuffix.
inline constexpr const char* kFrameNamePrefix = "frame_";
inline constexpr const char* kFrameNameSuffix = ".png";
/// The path of a frame in a frame folder (frame_00042.png, more digits beyond 99999 frames).
std::string frame_path(const std::string& frames_dir, long index, long frame_count);

/// Number of frames write_frames renders for this report and rate.
long frame_count(const ReportView& report, double fps);

/// Where `program` is found (itself if it contains a '/', else searched in PATH); empty if absent.
std::string find_program(const std::string& program);

// ---------------------------------------------------------------------------------------------
// Training curves.

struct TrainingRow {
  long generation = 0;
  double best_fitness = 0.0;
  double mean_fitness = 0.0;
};

struct TrainingCurve {
  std::string source;
  std::vector<TrainingRow> rows;
};

/// Parses "generation,best_fitness,mean_fitness" CSV text strictly (exact header, three fields per
/// row, integer increasing generations, finite numbers). Throws RenderError "source: line N: ...".
TrainingCurve parse_training_csv(std::string_view text, const std::string& source);

/// Reads and parses a training CSV file.
TrainingCurve load_training_csv(const std::string& path);

/// Draws best and mean fitness per generation (log y when the values span more than two decades).
void write_training_plot(const TrainingCurve& curve, const PlotOptions& options,
                         const std::string& png_path, const std::string& svg_path);

}  // namespace multinav::render
