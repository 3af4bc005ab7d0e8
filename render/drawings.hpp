// Building the display lists of the three drawings (path plot, frame, training curve), separate
// from writing files so tests can check layout and pixels directly.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "render/display_list.hpp"
#include "render/font.hpp"
#include "render/render.hpp"

namespace multinav::render {

/// Maps arena metres (y up) to image pixels (y down).
struct Viewport {
  float left = 0.0f;    // pixel x of arena x = 0
  float bottom = 0.0f;  // pixel y of arena y = 0
  float scale = 1.0f;   // pixels per metre
  Point to_px(const Vec2& p) const {
    return {left + static_cast<float>(p.x()) * scale, bottom - static_cast<float>(p.y()) * scale};
  }
};

/// A robot's disk radius in `vp` [px]: its own model's radius, so robots of a mixed fleet are
/// drawn at their own sizes in every drawing.
inline float disk_radius_px(const RobotReportView& robot, const Viewport& vp) {
  return static_cast<float>(robot.model.radius_m) * vp.scale;
}

/// The colour of the i-th robot of a drawing and its line style (render/palette.hpp).
Rgba robot_colour(std::size_t index);
Dash robot_dash(std::size_t index);
/// A sequential colour scale (viridis) at f in [0, 1] (clamped), for colour-by speed or time.
Rgba scale_colour(double f);

/// A "nice" step (1, 2 or 5 times a power of ten) giving at most `max_ticks` ticks over `range`.
double nice_step(double range, int max_ticks);
/// A tick value as text with just enough decimals for `step` (locale-independent).
std::string tick_label(double value, double step);
/// Fixed-point text with `digits` decimals (locale-independent).
std::string fixed_text(double value, int digits);

/// A preset's size, resolution, text sizes and line width (the one table of them).
FigureSize figure_preset(FigurePreset preset);
/// The path plot's arena mapping (the layout depends on text widths, hence the font).
Viewport path_plot_viewport(const ReportView& report, const PlotOptions& options, const Font& font);
/// The same for a `size` px wide page figure.
Viewport path_plot_viewport(const ReportView& report, int size, const Font& font);
/// Grid spacing of the path plot [m]: 1 m unless that would put lines closer than 6 px.
double path_plot_grid_step(const ReportView& report, int size, const Font& font);
DisplayList build_path_plot(const ReportView& report, const PlotOptions& options, const Font& font);
/// A `size` px wide page figure with default options.
DisplayList build_path_plot(const ReportView& report, int size, const Font& font);

Viewport frame_viewport(const ReportView& report, int size);
/// Half-width [s] of the time window around a contact in which frames show it: at least one
/// second, and wide enough that every contact falls into at least one frame.
double contact_window(double fps);
/// The frame at simulated time t_s; contacts within `contact_window_s` of t_s flash red.
DisplayList build_frame(const ReportView& report, int size, const Font& font, double t_s,
                        double contact_window_s = 1.0);

/// Ticks at lo, lo + step, ... up to hi (at least 1, at most 1000, whatever the magnitudes).
long training_tick_count(double lo, double hi, double step);
DisplayList build_training_plot(const TrainingCurve& curve, int size, const Font& font);

}  // namespace multinav::render
