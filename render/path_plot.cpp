// The path plot (the paper's Figure 2): arena to scale, 1 m grid, every robot's path with start
// and goal markers, footprints, contacts, legend and title. The figure has a physical size: text
// sizes are in points (legible in print at the chosen width), the height follows the arena's
// aspect ratio and the text, and margins are tight. Crowds stay readable: beyond kCrowdRobots
// coloured robots paths get thinner, the legend drops per-robot entries and rings move to key
// moments; a subset of robots can be highlighted, the others drawn faint.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "render/drawings.hpp"
#include "render/marks.hpp"

namespace multinav::render {
namespace {

constexpr Rgba kInk{30, 30, 30, 255};
constexpr Rgba kGrey{90, 90, 90, 255};
constexpr Rgba kGridGrey{222, 222, 222, 255};
constexpr Rgba kFaint{200, 200, 200, 255};
constexpr Rgba kNeutral{110, 110, 110, 255};
/// Start-marker radius [pt] (robot numbers inside are as large), and the smallest radius at which
/// the numbers are still drawn.
constexpr float kMarkerPt = 5.0f, kMinNumberPt = 3.5f;
/// Smallest spacing of grid lines [pt].
constexpr float kGridPt = 4.0f;
/// Most footprint rings (every dT) in one plot.
constexpr long kMaxFootprints = 8000;
/// Colour-scale paths are split into runs of this many levels.
constexpr int kScaleLevels = 48;

/// The plot's proportions. A name ending in `_tick`, `_label` or `_leg` is a multiple of that
/// text's size (tick labels, axis titles, legend) in px, `_u` of the line-width unit, `_pt` of a
/// point; the rest say what they are a fraction of.
struct PathPlotLayout {
  float margin_tick = 0.4f;  // around the figure
  float tick_len_tick = 0.45f;
  float line_pitch = 1.25f;     // of titles, tick labels and axis titles, in their own size
  float title_gap_tick = 0.6f;  // below the title block
  // Left of the arena: the y axis title, this gap, tick labels, this gap, the ticks.
  float y_title_gap_tick = 0.4f, tick_label_gap_tick = 0.3f;
  // Below it: the ticks, a line of tick labels (baseline this far down), this gap, the x title.
  float tick_baseline_tick = 1.05f, x_title_gap_tick = 0.45f, x_title_line_label = 1.05f;
  // Right of it: the legend after this gap, or only this gap.
  float legend_gap_tick = 0.8f, right_gap_tick = 0.6f;
  // The legend goes below when the arena would get less than this share of the width.
  float min_arena_share = 0.6f;
  // A tall arena is at most this many widths tall, and this share of kMaxSize.
  float max_height_of_width = 1.25f, max_height_of_max_size = 0.6f;
  float min_grid_px = 6.0f;
  // Tick labels at least this many widths of "00.0" (plus one text size) apart.
  float label_spacing_widths = 2.2f;
  // Paths; in a crowd they thin down to this share.
  float path_u = 2.6f, min_crowd_path_factor = 0.4f, faint_path_u = 1.2f;
  // Legend rows, swatches, padding, the gap from swatch to text; the colour bar's height, its
  // labels' line and its title's line.
  float legend_row_leg = 1.45f, legend_swatch_leg = 2.6f, legend_pad_leg = 0.6f;
  float legend_text_gap_leg = 0.5f;
  float bar_leg = 0.8f, bar_labels_leg = 1.3f, bar_title_leg = 1.4f;
  // Start markers: with large text (the slide preset) this share of the tick size, never below
  // min_marker_pt, and at most this share of the side of the square each robot has.
  float marker_of_tick_pt = 0.6f, min_marker_pt = 1.2f, marker_of_robot_side = 0.125f;
  float title_baseline_raise = 0.3f;  // of the line's text size, above the line's bottom
};
constexpr PathPlotLayout kLayout{};

std::string robot_time(const RobotReportView& r) {
  if (!r.reached || !r.travel_time_s) return "not reached";
  return fixed_text(*r.travel_time_s, 1) + " s";
}

/// `text` split at " · " into lines at most `width` wide (a part longer than that stays whole).
std::vector<std::string> wrap(const Font& font, const std::string& text, float size, float width) {
  static const std::string kSep = " \u00b7 ";
  std::vector<std::string> parts;
  for (std::size_t pos = 0;;) {
    const std::size_t at = text.find(kSep, pos);
    parts.push_back(text.substr(pos, at == std::string::npos ? std::string::npos : at - pos));
    if (at == std::string::npos) break;
    pos = at + kSep.size();
  }
  std::vector<std::string> lines;
  for (const std::string& p : parts) {
    if (!lines.empty() && font.text_width(lines.back() + kSep + p, size) <= width) {
      lines.back() += kSep + p;
    } else {
      lines.push_back(p);
    }
  }
  return lines;
}

enum class Swatch { line, palette, scale, start, goal, ring, yielded, contact, closest };

struct LegendEntry {
  Swatch swatch = Swatch::line;
  std::string text;
  Stroke stroke{};
  bool header = false;
};

/// Everything the drawing needs, resolved once: sizes in px, who is coloured, the layout.
struct Plan {
  FigureSize fig;
  float P = 1, u = 1;  // px per pt, line-width unit [px]
  float fs_tick = 10, fs_label = 10, fs_title = 12, fs_sub = 10, fs_leg = 10;
  float margin = 4, tick_len = 3;
  int width = 0, height = 0;
  Viewport vp;
  double grid = 1, label_step = 1;
  std::vector<std::string> title_lines, sub_lines;
  float title_top = 0;
  // Robots: colour slot (index into the palette) or -1 = faint.
  std::vector<int> slot;
  std::size_t coloured = 0;
  bool crowd = false;
  Rings rings = Rings::every_dt;
  ColourBy colour_by = ColourBy::robot;
  double scale_max = 1;  // colour-by: value at the top of the scale
  float path_w = 2.6f, marker_r = 10;
  bool numbers = true;
  // Legend.
  std::vector<LegendEntry> entries;
  bool legend_right = true;
  float leg_row = 12, leg_swatch = 30, leg_pad = 6, leg_entry_w = 100;
  int leg_cols = 1;
  float leg_x0 = 0, leg_y0 = 0, leg_w = 0, leg_h = 0, bar_h = 0;
};

std::string rings_text(Rings r) {
  return r == Rings::every_dt ? "footprint every \u0394T" : "footprint at contact, closest, stop";
}

std::string scale_title(ColourBy c) {
  return c == ColourBy::speed ? "speed [m/s]" : "time [s]";
}

/// Segment speeds of a path [m/s] (one per pair of consecutive samples).
double segment_speed(const PathSampleView& a, const PathSampleView& b) {
  const double dt = b.t_s - a.t_s;
  const double v = (b.pos - a.pos).norm() / dt;
  return std::isfinite(v) ? v : 0.0;
}

/// The colour slot's line style for robot i (palette), or the faint style.
Stroke path_stroke(const Plan& p, std::size_t i) {
  if (p.slot[i] < 0) return Stroke{kFaint, kLayout.faint_path_u * p.u};
  const auto s = static_cast<std::size_t>(p.slot[i]);
  return Stroke{robot_colour(s), p.path_w, robot_dash(s)};
}

void plan_sizes(Plan& p, const PlotOptions& options) {
  p.fig = resolve_figure(options);
  p.P = p.fig.px_per_pt();
  p.u = static_cast<float>(p.fig.line_pt) * p.P;
  p.fs_tick = static_cast<float>(p.fig.tick_pt) * p.P;
  p.fs_label = static_cast<float>(p.fig.label_pt) * p.P;
  p.fs_title = static_cast<float>(p.fig.title_pt) * p.P;
  p.fs_sub = p.fs_tick;
  p.fs_leg = static_cast<float>(p.fig.legend_pt) * p.P;
  p.margin = kLayout.margin_tick * p.fs_tick;
  p.tick_len = kLayout.tick_len_tick * p.fs_tick;
  p.width = p.fig.width_px;
}

/// Who is drawn in colour (a slot of the palette each), what colours the paths, the rings.
void plan_colours(Plan& p, const ReportView& report, const PlotOptions& options) {
  const std::size_t n = report.robots.size();
  const std::set<int> subset(options.robots.begin(), options.robots.end());
  p.slot.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (subset.empty() || subset.count(report.robots[i].id)) {
      p.slot[i] = static_cast<int>(p.coloured++);
    }
  }
  p.crowd = p.coloured > kCrowdRobots;
  p.colour_by = options.colour_by;
  p.rings = options.rings;
  if (p.rings == Rings::automatic) p.rings = p.crowd ? Rings::key_moments : Rings::every_dt;
  if (p.colour_by == ColourBy::speed) {
    double vmax = 0;
    for (const RobotReportView& r : report.robots) {
      for (std::size_t k = 1; k < r.path.size(); ++k) {
        vmax = std::max(vmax, segment_speed(r.path[k - 1], r.path[k]));
      }
    }
    p.scale_max = vmax > 0 ? vmax : 1.0;
  } else if (p.colour_by == ColourBy::time) {
    p.scale_max = report.end_time_s > 0 ? report.end_time_s : 1.0;
  }
  // Paths thin out with the number of coloured robots (area per robot shrinks).
  p.path_w = kLayout.path_u * p.u;
  if (p.crowd) {
    p.path_w *= std::max(kLayout.min_crowd_path_factor, std::sqrt(static_cast<float>(kCrowdRobots) /
                                                                  static_cast<float>(p.coloured)));
  }
}

std::string closest_text(const ReportView& report) {
  if (!report.closest_approach || !report.min_clearance_m) return "closest approach";
  return "closest: " + fixed_text(*report.min_clearance_m, 2) + " m, " +
         std::to_string(report.closest_approach->a) + "\u2013" +
         std::to_string(*report.closest_approach->b);
}

/// The legend's entries and the sizes of its rows, swatches and entries.
void plan_legend_entries(Plan& p, const ReportView& report, const Font& font) {
  const std::size_t n = report.robots.size();
  const bool by_robot = p.colour_by == ColourBy::robot;
  if (by_robot && !p.crowd && p.coloured > 0) {
    p.entries.push_back({Swatch::line, "Robot: travel time", {}, true});
    for (std::size_t i = 0; i < n; ++i) {
      if (p.slot[i] >= 0) {
        p.entries.push_back(
            {Swatch::line,
             std::to_string(report.robots[i].id) + ": " + robot_time(report.robots[i]),
             path_stroke(p, i)});
      }
    }
  }
  p.entries.push_back({Swatch::line, "Marks", {}, true});
  if (by_robot && p.crowd) {
    p.entries.push_back(
        {Swatch::palette, "path of a robot (" + std::to_string(p.coloured) + ")", {}});
  } else if (!by_robot) {
    p.entries.push_back({Swatch::scale, "path, coloured by " + scale_title(p.colour_by), {}});
  }
  if (p.coloured < n) {
    p.entries.push_back({Swatch::line, "other robots (" + std::to_string(n - p.coloured) + ")",
                         Stroke{kFaint, kLayout.faint_path_u * p.u}});
  }
  p.entries.push_back({Swatch::start, "start (robot number)", {}});
  p.entries.push_back({Swatch::goal, "goal", {}});
  if (p.rings != Rings::none) p.entries.push_back({Swatch::ring, rings_text(p.rings), {}});
  std::size_t yields = 0;
  for (const DecisionView& d : report.decisions) {
    const int i = report.index_of(d.robot);
    yields += d.role == Role::partial && d.round == 0 && i >= 0 &&
              p.slot[static_cast<std::size_t>(i)] >= 0;  // the coloured robots' yields are drawn
  }
  // Yield rings belong to the every-dT picture; in a crowd they bury the paths.
  if (p.rings == Rings::every_dt) {
    p.entries.push_back({Swatch::yielded, "yielded (" + std::to_string(yields) + ")", {}});
  }
  p.entries.push_back(
      {Swatch::contact, "contact (" + std::to_string(report.contacts.size()) + ")", {}});
  p.entries.push_back({Swatch::closest, closest_text(report), {}});
  p.leg_row = kLayout.legend_row_leg * p.fs_leg;
  p.leg_swatch = kLayout.legend_swatch_leg * p.fs_leg;
  p.leg_pad = kLayout.legend_pad_leg * p.fs_leg;
  float text_w = 0;
  for (const LegendEntry& e : p.entries)
    text_w = std::max(text_w, font.text_width(e.text, p.fs_leg));
  p.leg_entry_w = p.leg_swatch + kLayout.legend_text_gap_leg * p.fs_leg + text_w;
  p.bar_h = by_robot ? 0.0f
                     : kLayout.bar_leg * p.fs_leg + kLayout.bar_labels_leg * p.fs_leg +
                           p.fs_leg * kLayout.bar_title_leg;
}

/// The title and subtitle lines, wrapped to the width; returns the block's height [px].
float plan_titles(Plan& p, const ReportView& report, const Font& font) {
  std::string title = "Scene " + report.scene + " \u00b7 planner " + report.planner +
                      " \u00b7 strategy " + std::to_string(report.strategy);
  if (!report.preset.empty()) title += " \u00b7 preset " + report.preset;
  std::string sub = std::to_string(report.robots.size()) + " robots \u00b7 " +
                    (report.collision_free ? "collision-free"
                                           : std::to_string(report.contacts.size()) + " contacts") +
                    " \u00b7 " + (report.all_reached ? "all reached" : "not all reached");
  if (report.total_travel_time_s) {
    sub += " \u00b7 total travel time " + fixed_text(*report.total_travel_time_s, 1) + " s";
  }
  if (report.min_clearance_m) {
    sub += " \u00b7 min clearance " + fixed_text(*report.min_clearance_m, 2) + " m";
  }
  sub += " \u00b7 \u0394T = " + tick_label(report.dt_s, 0.01) + " s";
  const float text_span = static_cast<float>(p.width) - 2 * p.margin;
  p.title_lines = wrap(font, title, p.fs_title, text_span);
  p.sub_lines = wrap(font, sub, p.fs_sub, text_span);
  p.title_top = p.margin;
  return static_cast<float>(p.title_lines.size()) * kLayout.line_pitch * p.fs_title +
         static_cast<float>(p.sub_lines.size()) * kLayout.line_pitch * p.fs_sub +
         kLayout.title_gap_tick * p.fs_tick;
}

/// The horizontal layout: where the arena goes and at what scale.
struct ArenaFit {
  float left = 0, right = 0, scale = 1;  // [px], [px], [px/m]
};

/// y axis title, tick labels, arena, legend (right, or below when the arena would get less than
/// kLayout.min_arena_share of the width); sets the grid and label steps and the legend's side.
ArenaFit plan_arena(Plan& p, const ReportView& report, const Font& font) {
  const float W = static_cast<float>(p.width);
  const double aw = report.arena_w, ah = report.arena_h;
  auto left_block = [&](double step) {
    float lw = 0;
    for (int i = 0; i * step <= ah + 1e-9 && i < 1000; ++i) {
      lw = std::max(lw, font.text_width(tick_label(i * step, step), p.fs_tick));
    }
    return p.margin + kLayout.line_pitch * p.fs_label + kLayout.y_title_gap_tick * p.fs_tick + lw +
           kLayout.tick_label_gap_tick * p.fs_tick + p.tick_len;
  };
  const float leg_w_right = p.leg_entry_w + 2 * p.leg_pad;
  double step = nice_step(std::max(aw, ah), 5);
  ArenaFit fit{left_block(step), 0, 1};
  for (int pass = 0; pass < 2; ++pass) {
    const float right_leg = leg_w_right + kLayout.legend_gap_tick * p.fs_tick + p.margin;
    const float right_plain = p.margin + kLayout.right_gap_tick * p.fs_tick;
    p.legend_right = W - fit.left - right_leg >= kLayout.min_arena_share * W;
    fit.right = p.legend_right ? right_leg : right_plain;
    const float avail_w = std::max(8.0f, W - fit.left - fit.right);
    // A tall arena is capped at kLayout.max_height_of_width times the width (and the image at
    // kMaxSize).
    const float max_h =
        std::max(8.0f, std::min(kLayout.max_height_of_width * W,
                                static_cast<float>(kMaxSize) * kLayout.max_height_of_max_size));
    fit.scale = std::min(avail_w / static_cast<float>(aw), max_h / static_cast<float>(ah));
    // Labels at least 3.5 label widths apart, on multiples of the grid step.
    // Grid lines no closer than kGridPt (in print: a 1 m grid on a 70 m arena at 3.5 in would
    // be a grey wash), on 1-2-5 steps.
    const float min_gap = std::max(kLayout.min_grid_px, kGridPt * p.P);
    p.grid = fit.scale >= min_gap ? 1.0 : nice_step(min_gap / fit.scale, 1);
    const float label_px =
        kLayout.label_spacing_widths * font.text_width("00.0", p.fs_tick) + p.fs_tick;
    p.label_step = std::max(p.grid, nice_step(label_px / fit.scale, 1));
    step = p.label_step;
    fit.left = left_block(step);
  }
  return fit;
}

/// The rows the legend's entries take in `cols` columns (headers take a row of their own).
int legend_rows(const Plan& p, int cols) {
  int rows = 0, in_section = 0;
  for (const LegendEntry& e : p.entries) {
    if (e.header) {
      rows += (in_section + cols - 1) / cols + 1;
      in_section = 0;
    } else {
      ++in_section;
    }
  }
  return rows + (in_section + cols - 1) / cols;
}

/// The legend's box (right of the arena, or below it in columns) and the image's height.
void plan_legend_box(Plan& p, float arena_top) {
  const float W = static_cast<float>(p.width);
  const float bottom_block = p.tick_len + kLayout.line_pitch * p.fs_tick +
                             kLayout.x_title_gap_tick * p.fs_tick +
                             kLayout.x_title_line_label * p.fs_label + p.margin;
  float H = 0;
  if (p.legend_right) {
    p.leg_cols = 1;
    p.leg_w = p.leg_entry_w + 2 * p.leg_pad;
    p.leg_h = static_cast<float>(legend_rows(p, 1)) * p.leg_row + 2 * p.leg_pad + p.bar_h;
    p.leg_x0 = W - p.margin - p.leg_w;
    p.leg_y0 = arena_top;
    H = std::max(p.vp.bottom + bottom_block, p.leg_y0 + p.leg_h + p.margin);
  } else {
    const float span = W - 2 * p.margin - 2 * p.leg_pad;
    p.leg_cols = std::max(1, static_cast<int>(span / (p.leg_entry_w + p.fs_leg)));
    p.leg_w = W - 2 * p.margin;
    p.leg_h = static_cast<float>(legend_rows(p, p.leg_cols)) * p.leg_row + 2 * p.leg_pad + p.bar_h;
    p.leg_x0 = p.margin;
    p.leg_y0 = p.vp.bottom + bottom_block;
    H = p.leg_y0 + p.leg_h + p.margin;
  }
  p.height = std::clamp(static_cast<int>(std::ceil(H)), kMinSize, kMaxSize);
}

/// Markers: kMarkerPt, smaller when robots are many (a fraction of the side of the square each
/// robot has); their numbers (as large as the radius) only while they stay legible.
void plan_markers(Plan& p, std::size_t robots, float arena_w_px, float arena_h_px) {
  const float area = arena_w_px * arena_h_px;
  const float per_robot = std::sqrt(area / static_cast<float>(std::max<std::size_t>(1, robots)));
  // (Presets with large text, the slide, get markers in proportion.)
  const float marker_pt =
      std::max(kMarkerPt, kLayout.marker_of_tick_pt * static_cast<float>(p.fig.tick_pt));
  p.marker_r = std::max(kLayout.min_marker_pt * p.P,
                        std::min(marker_pt * p.P, kLayout.marker_of_robot_side * per_robot));
  p.numbers = p.marker_r >= kMinNumberPt * p.P;
}

Plan make_plan(const ReportView& report, const PlotOptions& options, const Font& font) {
  Plan p;
  plan_sizes(p, options);
  plan_colours(p, report, options);
  plan_legend_entries(p, report, font);
  const float title_h = plan_titles(p, report, font);
  const ArenaFit fit = plan_arena(p, report, font);
  const float W = static_cast<float>(p.width);
  const float arena_w_px = fit.scale * static_cast<float>(report.arena_w);
  const float arena_h_px = fit.scale * static_cast<float>(report.arena_h);
  const float arena_top = p.title_top + title_h;
  p.vp.scale = fit.scale;
  p.vp.left = fit.left + (W - fit.left - fit.right - arena_w_px) / 2;
  p.vp.bottom = arena_top + arena_h_px;
  plan_legend_box(p, arena_top);
  plan_markers(p, report.robots.size(), arena_w_px, arena_h_px);
  return p;
}

Rgba marker_colour(const Plan& p, std::size_t i) {
  if (p.slot[i] < 0) return kFaint;
  if (p.colour_by != ColourBy::robot) return Rgba{60, 60, 60, 255};
  return robot_colour(static_cast<std::size_t>(p.slot[i]));
}

void draw_path(DisplayList& dl, const Plan& p, const RobotReportView& r, std::size_t i) {
  std::vector<Point> pts;
  const Stroke base = path_stroke(p, i);
  if (p.slot[i] < 0 || p.colour_by == ColourBy::robot || r.path.size() < 2) {
    pts.reserve(r.path.size());
    for (const PathSampleView& s : r.path) pts.push_back(p.vp.to_px(s.pos));
    if (pts.size() == 1) pts.push_back(pts.front());
    dl.polyline(std::move(pts), base);
    return;
  }
  // Colour scale: runs of consecutive segments on the same level become one polyline.
  auto level = [&](std::size_t k) {
    const double v = p.colour_by == ColourBy::speed ? segment_speed(r.path[k - 1], r.path[k])
                                                    : 0.5 * (r.path[k - 1].t_s + r.path[k].t_s);
    const double f = std::clamp(v / p.scale_max, 0.0, 1.0);
    return std::min(kScaleLevels - 1, static_cast<int>(f * kScaleLevels));
  };
  Stroke s = base;
  s.dash = Dash::solid;
  std::size_t k = 1;
  while (k < r.path.size()) {
    const int lv = level(k);
    pts = {p.vp.to_px(r.path[k - 1].pos)};
    while (k < r.path.size() && level(k) == lv) pts.push_back(p.vp.to_px(r.path[k++].pos));
    s.colour = scale_colour((lv + 0.5) / kScaleLevels);
    dl.polyline(std::move(pts), s);
  }
}

void draw_rings(DisplayList& dl, const Plan& p, const ReportView& report, std::size_t i) {
  const RobotReportView& r = report.robots[i];
  const float robot_px = disk_radius_px(r, p.vp);
  Rgba c = p.slot[i] < 0 ? kFaint : marker_colour(p, i);
  c.a = 100;
  const Stroke ring{c, std::max(0.6f * p.u, (p.crowd ? 1.0f : 1.3f) * p.u)};
  if (p.rings == Rings::every_dt) {
    const double t_end = r.path.back().t_s;
    // Keep pathological reports (tiny dT, long runs, huge robots) bounded: kMaxFootprints rings of
    // up to 30 px radius in all (fewer when larger), shared by the robots (at least 20 each).
    const double budget = kMaxFootprints * std::min(1.0, 30.0 / std::max(1.0f, robot_px));
    const long per_robot =
        std::max(20L, static_cast<long>(budget / static_cast<double>(report.robots.size())));
    const double nk_d = std::floor(std::min(t_end / report.dt_s, 1e15) + 1e-9) + 1;
    const long nk = static_cast<long>(nk_d);
    const long every = std::max(1L, nk / per_robot + 1);
    for (long k = 0; k < nk; k += every) {
      const PathSampleView s = sample_at(r, static_cast<double>(k) * report.dt_s);
      dl.circle(p.vp.to_px(s.pos), robot_px, std::nullopt, ring);
    }
  } else if (p.rings == Rings::key_moments) {
    Stroke key = ring;
    key.colour.a = 190;
    for (const ContactView& ct : report.contacts) {
      if (ct.a == r.id || (ct.b && *ct.b == r.id)) {
        dl.circle(p.vp.to_px(sample_at(r, ct.t_s).pos), robot_px, std::nullopt, key);
      }
    }
    if (const auto& ca = report.closest_approach; ca && (ca->a == r.id || *ca->b == r.id)) {
      dl.circle(p.vp.to_px(sample_at(r, ca->t_s).pos), robot_px, std::nullopt, key);
    }
    if (!r.reached) dl.circle(p.vp.to_px(r.path.back().pos), robot_px, std::nullopt, key);
  }
}

void draw_legend(DisplayList& dl, const Plan& p, const Font& font, const Marks& small,
                 float robot_px) {
  dl.begin_group("legend");
  dl.rect(p.leg_x0, p.leg_y0, p.leg_x0 + p.leg_w, p.leg_y0 + p.leg_h, Rgba{255, 255, 255, 255},
          Stroke{kGridGrey, 1.5f * p.u});
  const float col_w = p.legend_right ? p.leg_entry_w : p.leg_entry_w + p.fs_leg;
  float y = p.leg_y0 + p.leg_pad;
  int col = 0;
  auto baseline = [&](float top) { return top + p.leg_row / 2 + font.cap_height(p.fs_leg) / 2; };
  for (const LegendEntry& e : p.entries) {
    if (e.header) {
      if (col > 0) y += p.leg_row;
      col = 0;
      dl.text(e.text, {p.leg_x0 + p.leg_pad, baseline(y)}, p.fs_leg, kInk);
      y += p.leg_row;
      continue;
    }
    const float x = p.leg_x0 + p.leg_pad + static_cast<float>(col) * col_w;
    const float sw0 = x, sw1 = x + p.leg_swatch, cy = y + p.leg_row / 2;
    const Point mid{(sw0 + sw1) / 2, cy};
    switch (e.swatch) {
      case Swatch::line:
        dl.line({sw0, cy}, {sw1, cy}, e.stroke);
        break;
      case Swatch::palette:
      case Swatch::scale:
        for (int k = 0; k < 4; ++k) {
          const float a = sw0 + (sw1 - sw0) * static_cast<float>(k) / 4;
          const float b = sw0 + (sw1 - sw0) * static_cast<float>(k + 1) / 4;
          const Rgba c = e.swatch == Swatch::palette ? robot_colour(static_cast<std::size_t>(k))
                                                     : scale_colour((k + 0.5) / 4);
          dl.line({a, cy}, {b, cy}, Stroke{c, std::max(p.path_w, 1.5f * p.u)});
        }
        break;
      case Swatch::start:
        small.start(dl, mid, kNeutral, "");
        break;
      case Swatch::goal:
        small.goal(dl, mid, kNeutral, "");
        break;
      case Swatch::ring:
        dl.circle(mid, std::min(p.leg_row * 0.42f, std::max(robot_px, 3.0f)), std::nullopt,
                  Stroke{Rgba{110, 110, 110, 140}, 1.3f * p.u});
        break;
      case Swatch::yielded:
        small.yielded(dl, mid, std::min(p.leg_row * 0.3f, std::max(robot_px, 3.0f)));
        break;
      case Swatch::contact:
        small.contact(dl, mid, 0.8f);
        break;
      case Swatch::closest:
        small.closest(dl, mid);
        break;
    }
    dl.text(e.text, {sw1 + kLayout.legend_text_gap_leg * p.fs_leg, baseline(y)}, p.fs_leg, kInk);
    if (++col >= p.leg_cols) {
      col = 0;
      y += p.leg_row;
    }
  }
  if (col > 0) y += p.leg_row;
  dl.end_group();
  if (p.colour_by == ColourBy::robot) return;
  // Colour bar: the scale from 0 to its maximum, with three labels and its title.
  dl.begin_group("colour-bar");
  const float bx0 = p.leg_x0 + p.leg_pad;
  const float bx1 = std::min(p.leg_x0 + p.leg_w - p.leg_pad, bx0 + 30.0f * p.fs_leg);
  const float by0 = y + 0.2f * p.fs_leg, by1 = by0 + 0.8f * p.fs_leg;
  for (int k = 0; k < kScaleLevels; ++k) {
    const float a = bx0 + (bx1 - bx0) * static_cast<float>(k) / kScaleLevels;
    const float b = bx0 + (bx1 - bx0) * static_cast<float>(k + 1) / kScaleLevels;
    dl.rect(a, by0, b + 0.5f, by1, scale_colour((k + 0.5) / kScaleLevels), std::nullopt);
  }
  dl.rect(bx0, by0, bx1, by1, std::nullopt, Stroke{kGrey, 0.8f * p.u});
  const double step = nice_step(p.scale_max, 4);
  const float ly = by1 + 1.2f * p.fs_leg;
  for (int k = 0; k * step <= p.scale_max * (1 + 1e-9) && k < 100; ++k) {
    const float x = bx0 + (bx1 - bx0) * static_cast<float>(k * step / p.scale_max);
    dl.line({x, by1}, {x, by1 + 0.25f * p.fs_leg}, Stroke{kGrey, 0.8f * p.u});
    dl.text(tick_label(k * step, step), {x, ly}, p.fs_leg, kInk, Anchor::centre);
  }
  dl.text(scale_title(p.colour_by), {(bx0 + bx1) / 2, ly + 1.3f * p.fs_leg}, p.fs_leg, kInk,
          Anchor::centre);
  dl.end_group();
}

/// Grid, frame, ticks and their labels, axis titles.
void draw_axes(DisplayList& dl, const Plan& p, const ReportView& report, const Font& font) {
  const Viewport& vp = p.vp;
  const float u = p.u;
  const float x0 = vp.left, x1 = vp.left + vp.scale * static_cast<float>(report.arena_w);
  const float y1 = vp.bottom, y0 = vp.bottom - vp.scale * static_cast<float>(report.arena_h);
  dl.begin_group("grid");
  const Stroke grid_stroke{kGridGrey, std::max(0.5f, 1.0f * u)};
  for (int i = 0; i * p.grid <= report.arena_w + 1e-9; ++i) {
    const float x = vp.to_px({i * p.grid, 0.0}).x;
    dl.line({x, y0}, {x, y1}, grid_stroke);
  }
  for (int i = 0; i * p.grid <= report.arena_h + 1e-9; ++i) {
    const float y = vp.to_px({0.0, i * p.grid}).y;
    dl.line({x0, y}, {x1, y}, grid_stroke);
  }
  dl.end_group();
  dl.begin_group("axes");
  dl.rect(x0, y0, x1, y1, std::nullopt, Stroke{kGrey, 2.0f * u});
  const Stroke tick_stroke{kGrey, 1.5f * u};
  const double ls = p.label_step;
  for (int i = 0; i * ls <= report.arena_w + 1e-9; ++i) {
    const Point q = vp.to_px({i * ls, 0.0});
    dl.line({q.x, y1}, {q.x, y1 + p.tick_len}, tick_stroke);
    dl.text(tick_label(i * ls, ls), {q.x, y1 + p.tick_len + kLayout.tick_baseline_tick * p.fs_tick},
            p.fs_tick, kInk, Anchor::centre);
  }
  for (int i = 0; i * ls <= report.arena_h + 1e-9; ++i) {
    const Point q = vp.to_px({0.0, i * ls});
    dl.line({x0 - p.tick_len, q.y}, {x0, q.y}, tick_stroke);
    dl.text(tick_label(i * ls, ls),
            {x0 - p.tick_len - kLayout.tick_label_gap_tick * p.fs_tick,
             q.y + font.cap_height(p.fs_tick) / 2},
            p.fs_tick, kInk, Anchor::right);
  }
  dl.text("x [m]",
          {(x0 + x1) / 2, y1 + p.tick_len + kLayout.line_pitch * p.fs_tick +
                              kLayout.x_title_gap_tick * p.fs_tick + font.cap_height(p.fs_label)},
          p.fs_label, kInk, Anchor::centre);
  dl.text("y [m]", {p.margin + font.cap_height(p.fs_label), (y0 + y1) / 2}, p.fs_label, kInk,
          Anchor::centre, true);
  dl.end_group();
}

/// Paths, footprints and markers: faint robots first, each robot its own group.
void draw_robots(DisplayList& dl, const Plan& p, const ReportView& report, const Font& font,
                 const Marks& marks) {
  const std::size_t n = report.robots.size();
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.slot[i] < 0) order.push_back(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p.slot[i] >= 0) order.push_back(i);
  }
  dl.begin_group("robots");
  for (std::size_t i : order) {
    const RobotReportView& r = report.robots[i];
    dl.begin_group("robot-" + std::to_string(r.id));
    draw_rings(dl, p, report, i);
    draw_path(dl, p, r, i);
    dl.end_group();
  }
  dl.end_group();
  dl.begin_group("markers");
  const Marks faint(font, 0.6f * p.marker_r, 0.6f * p.u);
  for (std::size_t i : order) {
    const RobotReportView& r = report.robots[i];
    const bool shown = p.slot[i] >= 0;
    const Marks& m = shown ? marks : faint;
    const std::string label = shown && p.numbers ? std::to_string(r.id) : std::string();
    dl.begin_group("robot-" + std::to_string(r.id) + "-markers");
    m.goal(dl, p.vp.to_px(r.goal), marker_colour(p, i), label);
    m.start(dl, p.vp.to_px(r.path.front().pos), marker_colour(p, i), label);
    dl.end_group();
  }
  dl.end_group();
}

/// Where robots yielded (Strategy 2's partial coordination), at the decision's interval start;
/// contacts; the closest approach.
void draw_events(DisplayList& dl, const Plan& p, const ReportView& report, const Font& font,
                 const Marks& marks) {
  dl.begin_group("events");
  for (const DecisionView& d : report.decisions) {
    if (p.rings != Rings::every_dt) break;
    if (d.role != Role::partial || d.round != 0) continue;
    const int i = report.index_of(d.robot);
    if (p.slot[static_cast<std::size_t>(i)] < 0) continue;
    const RobotReportView& r = report.robots[static_cast<std::size_t>(i)];
    marks.yielded(dl, p.vp.to_px(sample_at(r, d.interval * report.dt_s).pos),
                  disk_radius_px(r, p.vp));
  }
  const Marks event_marks(font, std::max(p.marker_r, 3.0f * p.P), p.u);
  for (const ContactView& ct : report.contacts) event_marks.contact(dl, p.vp.to_px(ct.point), 1.0f);
  if (report.closest_approach) event_marks.closest(dl, p.vp.to_px(report.closest_approach->point));
  dl.end_group();
}

void draw_title(DisplayList& dl, const Plan& p, const Font& font) {
  const float W = static_cast<float>(p.width);
  dl.begin_group("title");
  float ty = p.title_top;
  const auto lines = [&](const std::vector<std::string>& text, float size, Rgba colour) {
    for (const std::string& line : text) {
      ty += kLayout.line_pitch * size;
      dl.text(line, {W / 2, ty - kLayout.title_baseline_raise * size},
              fit(font, line, size, W - 2 * p.margin), colour, Anchor::centre);
    }
  };
  lines(p.title_lines, p.fs_title, kInk);
  lines(p.sub_lines, p.fs_sub, kGrey);
  dl.end_group();
}

}  // namespace

Viewport path_plot_viewport(const ReportView& report, const PlotOptions& options,
                            const Font& font) {
  return make_plan(report, options, font).vp;
}

Viewport path_plot_viewport(const ReportView& report, int size, const Font& font) {
  PlotOptions o;
  o.size = size;
  return path_plot_viewport(report, o, font);
}

double path_plot_grid_step(const ReportView& report, int size, const Font& font) {
  PlotOptions o;
  o.size = size;
  return make_plan(report, o, font).grid;
}

DisplayList build_path_plot(const ReportView& report, int size, const Font& font) {
  PlotOptions o;
  o.size = size;
  return build_path_plot(report, o, font);
}

DisplayList build_path_plot(const ReportView& report, const PlotOptions& options,
                            const Font& font) {
  const Plan p = make_plan(report, options, font);
  DisplayList dl;
  dl.width = p.width;
  dl.height = p.height;
  const Marks marks(font, p.marker_r, p.u);
  draw_axes(dl, p, report, font);
  draw_robots(dl, p, report, font, marks);
  draw_events(dl, p, report, font, marks);
  draw_title(dl, p, font);
  const Marks small(font, std::min(p.leg_row * 0.42f, kMarkerPt * p.P), p.u);
  // The legend's footprint and yield symbols at the fleet's size (each robot's are its own).
  draw_legend(dl, p, font, small, static_cast<float>(report.fleet_model.radius_m) * p.vp.scale);
  return dl;
}

}  // namespace multinav::render
