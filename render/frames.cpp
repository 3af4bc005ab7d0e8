// One animation frame: robots as disks with heading, d_min ring, trail, line to the critical
// robot, conflict role (outline), clock and interval, contacts flashing red around their time.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "render/drawings.hpp"
#include "render/marks.hpp"

namespace multinav::render {
namespace {

/// The frame's layout. Lengths with `_side` are fractions of the image side S; those with `_u`
/// are multiples of the line-width unit u (1 px at 1024 px, at least 0.5 px).
struct FrameLayout {
  float top_side = 0.062f;     // title and clock bar
  float bottom_side = 0.070f;  // legend bar
  float side_side = 0.02f;     // left and right margins
  float arena_gap_side = 0.01f;
  float unit_px_per_side = 1.0f / 1024.0f;
  float min_unit_px = 0.5f;
  float marks_side = 1.3f;  // the contact mark as sized for an image side of 1.3 S
  // Grid lines no closer than this [px]; the grid is 1 m otherwise.
  float min_grid_px = 6.0f;
  float grid_u = 1.0f, frame_u = 2.0f;
  // Robots: disks no smaller than this, a heading radius, their number beside them.
  float min_robot_u = 3.0f;
  float outline_u = 1.0f;
  float heading_of_radius = 0.92f, heading_width_u = 1.5f, heading_width_of_radius = 0.22f;
  float number_side = 0.0145f;
  float number_offset_of_radius = 0.8f, number_gap_u = 2.0f;
  // Role outline: a ring this far outside the disk, this wide.
  float role_gap_u = 3.0f, role_width_u = 3.0f;
  std::uint8_t d_min_alpha = 70;
  float d_min_u = 1.5f;
  float trail_tint = 0.45f, trail_u = 2.0f;
  float goal_half_side = 0.006f, goal_u = 2.0f;
  // Arrows to the critical robot: shifted sideways (a mutual pair shows as two), ending short of
  // the other robot, with a head.
  float arrow_offset_u = 2.5f, arrow_end_gap_u = 4.0f, arrow_u = 2.2f;
  float arrow_head_u = 9.0f, arrow_head_half_u = 4.5f, arrow_tip_u = 2.0f;
  // Contacts: a ring around the robots, fading to this much at the window's edge.
  float contact_ring_gap_u = 7.0f, contact_ring_u = 4.0f;
  double contact_fade = 0.7;
  // Title and clock.
  float title_side = 0.019f, title_baseline_side = 0.040f;
  // Legend bar: a symbol box, its text, a gap; symbols of this radius.
  float legend_text_side = 0.0145f, legend_symbol_side = 0.035f, legend_gap_side = 0.022f;
  float legend_raise_side = 0.006f, legend_text_gap_side = 0.006f;
  float legend_radius_side = 0.0085f, legend_ring_of_radius = 1.4f;
};
constexpr FrameLayout kLayout{};

constexpr Rgba kInk{30, 30, 30, 255};
constexpr Rgba kGrey{90, 90, 90, 255};
constexpr Rgba kGridGrey{232, 232, 232, 255};
constexpr Rgba kOutline{40, 40, 40, 255};
constexpr Rgba kWhite{255, 255, 255, 255};

Rgba tint(Rgba c, float towards_white) {
  auto mix = [&](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(v + (255.0f - v) * towards_white));
  };
  return {mix(c.r), mix(c.g), mix(c.b), 255};
}

/// Role outline: zero (kept its plan) solid black, partial (yielded) dashed black; shapes rather
/// than colours so they read for every viewer and on every robot colour.
void role_ring(DisplayList& dl, Point c, float r, Role role, float u) {
  if (role == Role::free) return;
  dl.circle(c, r + kLayout.role_gap_u * u, std::nullopt,
            Stroke{Rgba{0, 0, 0, 255}, kLayout.role_width_u * u,
                   role == Role::zero ? Dash::solid : Dash::dashed});
}

/// What a frame at time t draws from: where each robot is, how large, and its decision.
struct FrameState {
  float S = 1, u = 1;  // image side [px], line-width unit [px]
  Viewport vp;
  int interval = 0;
  std::vector<PathSampleView> now;              // per robot, at t
  std::vector<float> radius_px;                 // per robot
  std::map<int, const DecisionView*> decision;  // robot id -> the decision in force

  Role role_of(int id) const {
    const auto it = decision.find(id);
    return it == decision.end() ? Role::free : it->second->role;
  }
};

FrameState frame_state(const ReportView& report, int size, double t) {
  FrameState f;
  f.S = static_cast<float>(size);
  f.u = std::max(kLayout.min_unit_px, f.S * kLayout.unit_px_per_side);
  f.vp = frame_viewport(report, size);
  // The decisions in force: those of the interval containing t, last round winning (re-picks).
  f.interval = static_cast<int>(std::floor(t / report.dt_s + 1e-9));
  for (const DecisionView& d : report.decisions) {
    if (d.interval != f.interval) continue;
    auto& slot = f.decision[d.robot];
    if (!slot || d.round >= slot->round) slot = &d;
  }
  const float min_r = kLayout.min_robot_u * f.u;
  for (const RobotReportView& r : report.robots) {
    f.now.push_back(sample_at(r, t));
    f.radius_px.push_back(std::max(min_r, disk_radius_px(r, f.vp)));
  }
  return f;
}

/// Grid (1 m, or coarser when lines would crowd) and arena frame.
void draw_arena(DisplayList& dl, const ReportView& report, const FrameState& f) {
  const Viewport& vp = f.vp;
  const float x0 = vp.left, x1 = vp.left + vp.scale * static_cast<float>(report.arena_w);
  const float y1 = vp.bottom, y0 = vp.bottom - vp.scale * static_cast<float>(report.arena_h);
  const double grid =
      vp.scale >= kLayout.min_grid_px ? 1.0 : nice_step(double{kLayout.min_grid_px} / vp.scale, 1);
  const Stroke grid_stroke{kGridGrey, kLayout.grid_u * f.u};
  for (int i = 0; i * grid <= report.arena_w + 1e-9; ++i) {
    const float x = vp.to_px({i * grid, 0.0}).x;
    dl.line({x, y0}, {x, y1}, grid_stroke);
  }
  for (int i = 0; i * grid <= report.arena_h + 1e-9; ++i) {
    const float y = vp.to_px({0.0, i * grid}).y;
    dl.line({x0, y}, {x1, y}, grid_stroke);
  }
  dl.rect(x0, y0, x1, y1, std::nullopt, Stroke{kGrey, kLayout.frame_u * f.u});
}

/// d_min rings (another robot's centre inside the ring is closer than d_min), trails (opaque
/// tints, so crossings stay clean) and goals.
void draw_rings_trails_goals(DisplayList& dl, const ReportView& report, const FrameState& f,
                             double t) {
  const float u = f.u;
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    Rgba c = robot_colour(i);
    c.a = kLayout.d_min_alpha;
    dl.circle(f.vp.to_px(f.now[i].pos), static_cast<float>(report.d_min_m) * f.vp.scale,
              std::nullopt, Stroke{c, kLayout.d_min_u * u});
  }
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotReportView& r = report.robots[i];
    std::vector<Point> pts;
    for (const PathSampleView& s : r.path) {
      if (s.t_s > t) break;
      pts.push_back(f.vp.to_px(s.pos));
    }
    pts.push_back(f.vp.to_px(f.now[i].pos));
    if (pts.size() >= 2) {
      dl.polyline(std::move(pts), Stroke{tint(robot_colour(i), kLayout.trail_tint),
                                         kLayout.trail_u * u, robot_dash(i)});
    }
    const Point g = f.vp.to_px(r.goal);
    const float h = kLayout.goal_half_side * f.S;
    dl.rect(g.x - h, g.y - h, g.x + h, g.y + h, std::nullopt,
            Stroke{robot_colour(i), kLayout.goal_u * u});
  }
}

/// Lines from each robot to its critical robot, shifted sideways so a mutual pair shows as two.
void draw_critical_arrows(DisplayList& dl, const ReportView& report, const FrameState& f) {
  const float u = f.u;
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const auto it = f.decision.find(report.robots[i].id);
    if (it == f.decision.end() || !it->second->critical) continue;
    const int j = report.index_of(*it->second->critical);
    if (j < 0 || static_cast<std::size_t>(j) == i) continue;
    const auto other = static_cast<std::size_t>(j);
    const float from = f.radius_px[i], to = f.radius_px[other];
    const Point a = f.vp.to_px(f.now[i].pos), b = f.vp.to_px(f.now[other].pos);
    const float dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len < from + to) continue;
    const float ux = dx / len, uy = dy / len, off = kLayout.arrow_offset_u * u;
    const float end = to + kLayout.arrow_end_gap_u * u;
    const Point p{a.x - uy * off + ux * from, a.y + ux * off + uy * from};
    const Point q{b.x - uy * off - ux * end, b.y + ux * off - uy * end};
    const Rgba c = robot_colour(i);
    dl.line(p, q, Stroke{c, kLayout.arrow_u * u});
    const float ah = kLayout.arrow_head_u * u, aw = kLayout.arrow_head_half_u * u;
    const float tip = kLayout.arrow_tip_u * u;
    dl.polygon({{q.x + ux * tip, q.y + uy * tip},
                {q.x - ux * ah - uy * aw, q.y - uy * ah + ux * aw},
                {q.x - ux * ah + uy * aw, q.y - uy * ah - ux * aw}},
               c, std::nullopt);
  }
}

/// Robots: disk, heading, role outline, number.
void draw_robots(DisplayList& dl, const ReportView& report, const FrameState& f) {
  const float u = f.u;
  const float fs_num = kLayout.number_side * f.S;
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const float r_px = f.radius_px[i];
    const Point c = f.vp.to_px(f.now[i].pos);
    role_ring(dl, c, r_px, f.role_of(report.robots[i].id), u);
    dl.circle(c, r_px, robot_colour(i), Stroke{kOutline, kLayout.outline_u * u});
    const double h = deg_to_rad(f.now[i].heading_deg);
    // Screen y points down, arena y up: the heading's y component flips.
    const Point tip{c.x + static_cast<float>(std::cos(h)) * r_px * kLayout.heading_of_radius,
                    c.y - static_cast<float>(std::sin(h)) * r_px * kLayout.heading_of_radius};
    dl.line(c, tip,
            Stroke{kWhite,
                   std::max(kLayout.heading_width_u * u, kLayout.heading_width_of_radius * r_px)});
    const float offset = r_px * kLayout.number_offset_of_radius;
    dl.text(std::to_string(report.robots[i].id),
            {c.x + offset + kLayout.number_gap_u * u, c.y - offset}, fs_num, kInk);
  }
}

/// Contacts near t: red ring around the robots involved and the red mark at the point, fading
/// with the distance from the contact's time.
void draw_contacts(DisplayList& dl, const ReportView& report, const FrameState& f,
                   const Marks& marks, double t, double window) {
  for (const ContactView& ct : report.contacts) {
    const double d = std::abs(t - ct.t_s);
    if (d > window) continue;
    const float fade = static_cast<float>(1.0 - kLayout.contact_fade * d / window);
    Rgba red = kContactRed;
    red.a = static_cast<std::uint8_t>(255 * fade);
    for (std::optional<int> id : {std::optional<int>(ct.a), ct.b}) {
      if (!id) continue;
      const int k = report.index_of(*id);
      if (k >= 0) {
        const auto robot = static_cast<std::size_t>(k);
        dl.circle(f.vp.to_px(f.now[robot].pos),
                  f.radius_px[robot] + kLayout.contact_ring_gap_u * f.u, std::nullopt,
                  Stroke{red, kLayout.contact_ring_u * f.u});
      }
    }
    marks.contact(dl, f.vp.to_px(ct.point), fade);
  }
}

void draw_title_and_clock(DisplayList& dl, const ReportView& report, const FrameState& f,
                          const Font& font, double t) {
  const float S = f.S;
  const float fs_top = kLayout.title_side * S;
  const float top_y = kLayout.title_baseline_side * S;
  std::string title = report.scene + " \u00b7 " + report.planner + " \u00b7 strategy " +
                      std::to_string(report.strategy);
  const std::string clock = "t = " + fixed_text(t, 2) + " s \u00b7 interval " +
                            std::to_string(f.interval) +
                            " (\u0394T = " + tick_label(report.dt_s, 0.01) + " s)";
  const float clock_w = font.text_width(clock, fs_top);
  const float side = kLayout.side_side;
  dl.text(title, {side * S, top_y}, fit(font, title, fs_top, S * (1 - 3 * side) - clock_w), kInk);
  dl.text(clock, {S * (1 - side), top_y}, fs_top, kInk, Anchor::right);
}

/// "zero: keeps its plan": a role's name and meaning, as the viewer's legend says it.
std::string role_label(Role role) {
  const auto i = static_cast<std::size_t>(role);
  return std::string(kRoleNames[i]) + ": " + std::string(kRoleMeanings[i]);
}

/// The legend bar's symbols, in order.
enum class LegendMark { zero, partial, critical, d_min, contact };

void draw_legend_mark(DisplayList& dl, LegendMark mark, Point c, float symbol_w, float radius,
                      const Marks& marks, float u) {
  const Rgba swatch{150, 150, 150, 255};
  switch (mark) {
    case LegendMark::zero:
    case LegendMark::partial:
      role_ring(dl, c, radius, mark == LegendMark::zero ? Role::zero : Role::partial, u);
      dl.circle(c, radius, swatch, Stroke{kOutline, kLayout.outline_u * u});
      break;
    case LegendMark::critical: {
      const float ah = kLayout.arrow_head_u * u, aw = kLayout.arrow_head_half_u * u;
      dl.line({c.x - symbol_w / 2, c.y}, {c.x + symbol_w / 2 - 8 * u, c.y},
              Stroke{kGrey, kLayout.arrow_u * u});
      dl.polygon({{c.x + symbol_w / 2, c.y},
                  {c.x + symbol_w / 2 - ah, c.y - aw},
                  {c.x + symbol_w / 2 - ah, c.y + aw}},
                 kGrey, std::nullopt);
      break;
    }
    case LegendMark::d_min:
      dl.circle(c, radius * kLayout.legend_ring_of_radius, std::nullopt,
                Stroke{Rgba{90, 90, 90, 110}, kLayout.d_min_u * u});
      break;
    case LegendMark::contact:
      marks.contact(dl, c, 1.0f);
      break;
  }
}

/// Legend bar: what the marks mean, centred, shrunk to fit the width.
void draw_legend(DisplayList& dl, const ReportView& report, const FrameState& f, const Font& font,
                 const Marks& marks) {
  const float S = f.S;
  const std::string dmin = "d_min ring (" + tick_label(report.d_min_m, 0.01) + " m)";
  const std::array<std::pair<LegendMark, std::string>, 5> items = {{
      {LegendMark::zero, role_label(Role::zero)},
      {LegendMark::partial, role_label(Role::partial)},
      {LegendMark::critical, "critical robot"},
      {LegendMark::d_min, dmin},
      {LegendMark::contact, "contact"},
  }};
  float fs = kLayout.legend_text_side * S;
  const float sym = kLayout.legend_symbol_side * S, gap = kLayout.legend_gap_side * S;
  const float span = S * (1 - 2 * kLayout.side_side);
  float total = 0;
  for (const auto& item : items) total += sym + font.text_width(item.second, fs) + gap;
  if (total > span) fs *= span / total, total = span;
  float x = (S - total) / 2;
  const float cy = S - 0.5f * kLayout.bottom_side * S + kLayout.legend_raise_side * S;
  const float base = cy + font.cap_height(fs) / 2;
  const float radius = kLayout.legend_radius_side * S;
  for (const auto& [mark, text] : items) {
    draw_legend_mark(dl, mark, {x + sym / 2, cy}, sym, radius, marks, f.u);
    dl.text(text, {x + sym + kLayout.legend_text_gap_side * S, base}, fs, kInk);
    x += sym + font.text_width(text, fs) + gap;
  }
}

}  // namespace

Viewport frame_viewport(const ReportView& report, int size) {
  const float s = static_cast<float>(size);
  const float aw = s * (1.0f - 2 * kLayout.side_side);
  const float ah = s * (1.0f - kLayout.top_side - kLayout.bottom_side - kLayout.arena_gap_side);
  Viewport v;
  v.scale =
      std::min(aw / static_cast<float>(report.arena_w), ah / static_cast<float>(report.arena_h));
  const float w = v.scale * static_cast<float>(report.arena_w);
  const float h = v.scale * static_cast<float>(report.arena_h);
  v.left = (s - w) / 2;
  v.bottom = s * kLayout.top_side + (ah - h) / 2 + h;
  return v;
}

double contact_window(double fps) {
  return std::max(1.0, 1.5 / fps);
}

DisplayList build_frame(const ReportView& report, int size, const Font& font, double t,
                        double window) {
  DisplayList dl;
  dl.width = dl.height = size;
  const FrameState f = frame_state(report, size, t);
  const Marks marks = Marks::for_side(font, f.S * kLayout.marks_side);
  draw_arena(dl, report, f);
  draw_rings_trails_goals(dl, report, f, t);
  draw_critical_arrows(dl, report, f);
  draw_robots(dl, report, f);
  draw_contacts(dl, report, f, marks, t, window);
  draw_title_and_clock(dl, report, f, font, t);
  draw_legend(dl, report, f, font, marks);
  return dl;
}

}  // namespace multinav::render
