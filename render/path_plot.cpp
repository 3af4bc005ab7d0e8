// The path plot (the paper's Figure 2): arena to scale, 1 m grid, every robot's path with start
// and goal markers, its footprint at each planning-interval boundary, contacts, legend and title.
// Sizes are fractions of the image side so that every size looks the same, only sharper.
#include <algorithm>
#include <cmath>

#include "render/drawings.hpp"
#include "render/marks.hpp"

namespace multinav::render {
namespace {

// Layout, as fractions of the image side.
constexpr float kLeft = 0.072f;     // y tick labels and axis title
constexpr float kRight = 0.215f;    // legend column and gap
constexpr float kTitle = 0.085f;    // title block above the arena
constexpr float kBelow = 0.062f;    // x tick labels and axis title below the arena
constexpr float kLegendW = 0.185f;  // legend box width

constexpr Rgba kInk{30, 30, 30, 255};
constexpr Rgba kGrey{90, 90, 90, 255};
constexpr Rgba kGridGrey{222, 222, 222, 255};

std::string robot_time(const RobotView& r) {
  if (!r.reached || !r.travel_time_s) return "not reached";
  return fixed_text(*r.travel_time_s, 1) + " s";
}

}  // namespace

Viewport path_plot_viewport(const ReportView& report, int size) {
  const float s = static_cast<float>(size);
  const float aw = s * (1.0f - kLeft - kRight);
  const float ah = s * (1.0f - kTitle - kBelow - 0.03f);
  const float scale =
      std::min(aw / static_cast<float>(report.arena_w), ah / static_cast<float>(report.arena_h));
  const float w = scale * static_cast<float>(report.arena_w);
  const float h = scale * static_cast<float>(report.arena_h);
  // Centre the title + arena + labels block vertically, the arena horizontally in its column.
  const float block = s * kTitle + h + s * kBelow;
  const float top = std::max(0.0f, (s - block) / 2) + s * kTitle;
  Viewport v;
  v.scale = scale;
  v.left = s * kLeft + (aw - w) / 2;
  v.bottom = top + h;
  return v;
}

double path_plot_grid_step(const ReportView& report, int size) {
  const double scale = path_plot_viewport(report, size).scale;
  if (scale >= 6.0) return 1.0;
  return nice_step(6.0 / scale, 1);
}

DisplayList build_path_plot(const ReportView& report, int size, const Font& font) {
  const float S = static_cast<float>(size);
  const float u = std::max(0.5f, S / 1600.0f);  // line-width unit: 1 px at 1600 px
  DisplayList dl;
  dl.width = dl.height = size;
  const Viewport vp = path_plot_viewport(report, size);
  const float x0 = vp.left, x1 = vp.left + vp.scale * static_cast<float>(report.arena_w);
  const float y1 = vp.bottom, y0 = vp.bottom - vp.scale * static_cast<float>(report.arena_h);
  const Marks marks(font, S);

  // --- grid, frame, ticks -------------------------------------------------------------------
  const double grid = path_plot_grid_step(report, size);
  const Stroke grid_stroke{kGridGrey, std::max(1.0f, 1.0f * u)};
  for (int i = 0; i * grid <= report.arena_w + 1e-9; ++i) {
    const float x = vp.to_px({i * grid, 0.0}).x;
    dl.line({x, y0}, {x, y1}, grid_stroke);
  }
  for (int i = 0; i * grid <= report.arena_h + 1e-9; ++i) {
    const float y = vp.to_px({0.0, i * grid}).y;
    dl.line({x0, y}, {x1, y}, grid_stroke);
  }
  dl.rect(x0, y0, x1, y1, std::nullopt, Stroke{kGrey, 2.0f * u});

  const float fs_tick = 0.0115f * S;
  const float fs_axis = 0.013f * S;
  const float tick_len = 0.005f * S;
  const Stroke tick_stroke{kGrey, 1.5f * u};
  // Labels no closer than ~3.5% of the image, on multiples of the grid step.
  const double label_step = std::max(grid, nice_step(0.035 * S / vp.scale, 1));
  for (int i = 0; i * label_step <= report.arena_w + 1e-9; ++i) {
    const Point p = vp.to_px({i * label_step, 0.0});
    dl.line({p.x, y1}, {p.x, y1 + tick_len}, tick_stroke);
    dl.text(tick_label(i * label_step, label_step), {p.x, y1 + tick_len + 1.15f * fs_tick}, fs_tick,
            kInk, Anchor::centre);
  }
  for (int i = 0; i * label_step <= report.arena_h + 1e-9; ++i) {
    const Point p = vp.to_px({0.0, i * label_step});
    dl.line({x0 - tick_len, p.y}, {x0, p.y}, tick_stroke);
    dl.text(tick_label(i * label_step, label_step),
            {x0 - tick_len - 0.004f * S, p.y + font.cap_height(fs_tick) / 2}, fs_tick, kInk,
            Anchor::right);
  }
  dl.text("x [m]", {(x0 + x1) / 2, y1 + tick_len + 1.15f * fs_tick + 1.6f * fs_axis}, fs_axis, kInk,
          Anchor::centre);
  dl.text("y [m]", {x0 - 0.052f * S, (y0 + y1) / 2}, fs_axis, kInk, Anchor::centre, true);

  // --- footprints, paths, markers -------------------------------------------------------------
  const float robot_px = static_cast<float>(report.radius_m) * vp.scale;
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotView& r = report.robots[i];
    Rgba c = robot_colour(i);
    c.a = 100;
    const double t_end = r.path.back().t_s;
    // Keep pathological reports (tiny dT, long runs) bounded: at most 4000 footprints per robot.
    const long n = static_cast<long>(std::floor(t_end / report.dt_s + 1e-9)) + 1;
    const long every = std::max(1L, n / 4000 + 1);
    for (long k = 0; k < n; k += every) {
      const PathSample s = sample_at(r, static_cast<double>(k) * report.dt_s);
      dl.circle(vp.to_px(s.pos), robot_px, std::nullopt, Stroke{c, std::max(1.0f, 1.3f * u)});
    }
  }
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotView& r = report.robots[i];
    std::vector<Point> pts;
    pts.reserve(r.path.size());
    for (const PathSample& s : r.path) pts.push_back(vp.to_px(s.pos));
    if (pts.size() == 1) pts.push_back(pts.front());
    dl.polyline(std::move(pts), Stroke{robot_colour(i), 2.6f * u, robot_dash(i)});
  }
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotView& r = report.robots[i];
    marks.goal(dl, vp.to_px(r.goal), robot_colour(i), std::to_string(r.id));
  }
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotView& r = report.robots[i];
    marks.start(dl, vp.to_px(r.path.front().pos), robot_colour(i), std::to_string(r.id));
  }
  // Where robots yielded (Strategy 2's partial coordination), at the decision's interval start.
  std::size_t yield_count = 0;
  for (const DecisionView& d : report.decisions) {
    if (d.role != Role::partial || d.round != 0) continue;
    const int i = report.index_of(d.robot);
    marks.yielded(dl, vp.to_px(sample_at(report.robots[i], d.interval * report.dt_s).pos),
                  robot_px);
    ++yield_count;
  }
  for (const ContactView& ct : report.contacts) marks.contact(dl, vp.to_px(ct.point), 1.0f);
  if (report.closest_approach) marks.closest(dl, vp.to_px(report.closest_approach->point));

  // --- title ---------------------------------------------------------------------------------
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
  const float title_y = y0 - kTitle * S + 0.030f * S;
  dl.text(title, {S / 2, title_y}, fit(font, title, 0.020f * S, 0.94f * S), kInk, Anchor::centre);
  dl.text(sub, {S / 2, title_y + 0.030f * S}, fit(font, sub, 0.0130f * S, 0.94f * S), kGrey,
          Anchor::centre);

  // --- legend --------------------------------------------------------------------------------
  const float lx0 = S * (1.0f - kLegendW - 0.02f), lx1 = S * (1.0f - 0.02f);
  const float ltop = y0;
  const std::size_t n_marks = 6;
  float row = 0.024f * S;
  float fs = 0.0115f * S;
  // Shrink rows to fit all robots in the arena's height; below a legible size, list the first
  // ones and say how many are left out.
  const float avail = std::max(y1 - ltop, 0.3f * S) - 0.03f * S;
  std::size_t shown = report.robots.size();
  const float need = row * static_cast<float>(shown + n_marks + 3);
  if (need > avail) {
    const float f = std::max(0.5f, avail / need);
    row *= f;
    fs *= f;
    const std::size_t fit_rows = static_cast<std::size_t>(avail / row);
    if (fit_rows < shown + n_marks + 3) shown = fit_rows > n_marks + 4 ? fit_rows - n_marks - 4 : 0;
  }
  const bool truncated = shown < report.robots.size();
  const std::size_t rows = shown + (truncated ? 1 : 0) + n_marks + 3;
  const float lbottom = ltop + row * static_cast<float>(rows) + 0.4f * row;
  dl.rect(lx0, ltop, lx1, lbottom, Rgba{255, 255, 255, 255}, Stroke{kGridGrey, 1.5f * u});
  const float pad = 0.012f * S;
  float y = ltop + row;
  auto baseline = [&](float row_top) { return row_top + row / 2 + font.cap_height(fs) / 2; };
  dl.text("Robot: travel time", {lx0 + pad, baseline(y - row * 0.6f)}, fs, kInk);
  y += row * 0.4f;
  const float sw0 = lx0 + pad, sw1 = lx0 + pad + 0.040f * S;
  for (std::size_t i = 0; i < shown; ++i) {
    const RobotView& r = report.robots[i];
    const float cy = y + row / 2;
    dl.line({sw0, cy}, {sw1, cy}, Stroke{robot_colour(i), 2.6f * u, robot_dash(i)});
    dl.text(std::to_string(r.id) + ": " + robot_time(r), {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
    y += row;
  }
  if (truncated) {
    dl.text("\u2026 and " + std::to_string(report.robots.size() - shown) + " more",
            {sw1 + 0.008f * S, baseline(y)}, fs, kGrey);
    y += row;
  }
  y += row * 0.5f;
  dl.text("Marks", {lx0 + pad, baseline(y - row * 0.1f)}, fs, kInk);
  y += row;
  const Rgba neutral{110, 110, 110, 255};
  const float mx = (sw0 + sw1) / 2;
  const Marks small(font, S * std::min(1.0f, row / (0.024f * S)));
  small.start(dl, {mx, y + row / 2}, neutral, "");
  dl.text("start (robot number)", {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
  y += row;
  small.goal(dl, {mx, y + row / 2}, neutral, "");
  dl.text("goal", {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
  y += row;
  const float fr = std::min(row * 0.42f, std::max(robot_px, 3.0f));
  dl.circle({mx, y + row / 2}, fr, std::nullopt, Stroke{Rgba{110, 110, 110, 140}, 1.3f * u});
  dl.text("footprint every \u0394T", {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
  y += row;
  small.yielded(dl, {mx, y + row / 2}, fr);
  dl.text("yielded (" + std::to_string(yield_count) + ")", {sw1 + 0.008f * S, baseline(y)}, fs,
          kInk);
  y += row;
  small.contact(dl, {mx, y + row / 2}, 0.8f);
  dl.text("contact (" + std::to_string(report.contacts.size()) + ")",
          {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
  y += row;
  small.closest(dl, {mx, y + row / 2});
  const std::string closest_label = report.closest_approach && report.min_clearance_m
                                        ? "closest: " + fixed_text(*report.min_clearance_m, 2) +
                                              " m, " + std::to_string(report.closest_approach->a) +
                                              "\u2013" + std::to_string(*report.closest_approach->b)
                                        : std::string("closest approach");
  dl.text(closest_label, {sw1 + 0.008f * S, baseline(y)}, fs, kInk);
  return dl;
}

}  // namespace multinav::render
