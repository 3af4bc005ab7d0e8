// One animation frame: robots as disks with heading, d_min ring, trail, line to the critical
// robot, conflict role (outline), clock and interval, contacts flashing red around their time.
#include <algorithm>
#include <cmath>
#include <map>

#include "render/drawings.hpp"
#include "render/marks.hpp"

namespace multinav::render {
namespace {

constexpr float kTop = 0.062f;     // title and clock bar
constexpr float kBottom = 0.070f;  // legend bar
constexpr float kSide = 0.02f;

constexpr Rgba kInk{30, 30, 30, 255};
constexpr Rgba kGrey{90, 90, 90, 255};
constexpr Rgba kGridGrey{232, 232, 232, 255};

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
  dl.circle(c, r + 3.0f * u, std::nullopt,
            Stroke{Rgba{0, 0, 0, 255}, 3.0f * u, role == Role::zero ? Dash::solid : Dash::dashed});
}

}  // namespace

Viewport frame_viewport(const ReportView& report, int size) {
  const float s = static_cast<float>(size);
  const float aw = s * (1.0f - 2 * kSide), ah = s * (1.0f - kTop - kBottom - 0.01f);
  Viewport v;
  v.scale =
      std::min(aw / static_cast<float>(report.arena_w), ah / static_cast<float>(report.arena_h));
  const float w = v.scale * static_cast<float>(report.arena_w);
  const float h = v.scale * static_cast<float>(report.arena_h);
  v.left = (s - w) / 2;
  v.bottom = s * kTop + (ah - h) / 2 + h;
  return v;
}

double contact_window(double fps) {
  return std::max(1.0, 1.5 / fps);
}

DisplayList build_frame(const ReportView& report, int size, const Font& font, double t,
                        double window) {
  const float S = static_cast<float>(size);
  const float u = std::max(0.5f, S / 1024.0f);
  DisplayList dl;
  dl.width = dl.height = size;
  const Viewport vp = frame_viewport(report, size);
  const float x0 = vp.left, x1 = vp.left + vp.scale * static_cast<float>(report.arena_w);
  const float y1 = vp.bottom, y0 = vp.bottom - vp.scale * static_cast<float>(report.arena_h);
  const Marks marks = Marks::for_side(font, S * 1.3f);

  // Grid (1 m, or coarser when lines would crowd) and arena frame.
  const double grid = vp.scale >= 6.0f ? 1.0 : nice_step(6.0 / vp.scale, 1);
  for (int i = 0; i * grid <= report.arena_w + 1e-9; ++i) {
    const float x = vp.to_px({i * grid, 0.0}).x;
    dl.line({x, y0}, {x, y1}, Stroke{kGridGrey, 1.0f * u});
  }
  for (int i = 0; i * grid <= report.arena_h + 1e-9; ++i) {
    const float y = vp.to_px({0.0, i * grid}).y;
    dl.line({x0, y}, {x1, y}, Stroke{kGridGrey, 1.0f * u});
  }
  dl.rect(x0, y0, x1, y1, std::nullopt, Stroke{kGrey, 2.0f * u});

  // The decisions in force: those of the interval containing t, last round winning (re-picks).
  const int interval = static_cast<int>(std::floor(t / report.dt_s + 1e-9));
  std::map<int, const DecisionView*> decision;  // robot id -> decision
  for (const DecisionView& d : report.decisions) {
    if (d.interval != interval) continue;
    auto& slot = decision[d.robot];
    if (!slot || d.round >= slot->round) slot = &d;
  }

  std::vector<PathSampleView> now(report.robots.size());
  for (std::size_t i = 0; i < report.robots.size(); ++i) now[i] = sample_at(report.robots[i], t);
  const float min_r = 3.0f * u;
  const float r_px = std::max(min_r, static_cast<float>(report.radius_m) * vp.scale);

  // d_min rings: another robot's centre inside the ring is closer than d_min.
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    Rgba c = robot_colour(i);
    c.a = 70;
    dl.circle(vp.to_px(now[i].pos), static_cast<float>(report.d_min_m) * vp.scale, std::nullopt,
              Stroke{c, 1.5f * u});
  }
  // Trails (opaque tints, so crossings stay clean) and goals.
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const RobotReportView& r = report.robots[i];
    std::vector<Point> pts;
    for (const PathSampleView& s : r.path) {
      if (s.t_s > t) break;
      pts.push_back(vp.to_px(s.pos));
    }
    pts.push_back(vp.to_px(now[i].pos));
    if (pts.size() >= 2) {
      dl.polyline(std::move(pts), Stroke{tint(robot_colour(i), 0.45f), 2.0f * u, robot_dash(i)});
    }
    const Point g = vp.to_px(r.goal);
    const float h = 0.006f * S;
    dl.rect(g.x - h, g.y - h, g.x + h, g.y + h, std::nullopt, Stroke{robot_colour(i), 2.0f * u});
  }
  // Lines to the critical robot, shifted sideways so a mutual pair shows as two lines.
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const auto it = decision.find(report.robots[i].id);
    if (it == decision.end() || !it->second->critical) continue;
    const int j = report.index_of(*it->second->critical);
    if (j < 0 || static_cast<std::size_t>(j) == i) continue;
    const Point a = vp.to_px(now[i].pos), b = vp.to_px(now[static_cast<std::size_t>(j)].pos);
    const float dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len < 2 * r_px) continue;
    const float ux = dx / len, uy = dy / len, off = 2.5f * u;
    const Point p{a.x - uy * off + ux * r_px, a.y + ux * off + uy * r_px};
    const Point q{b.x - uy * off - ux * (r_px + 4 * u), b.y + ux * off - uy * (r_px + 4 * u)};
    const Rgba c = robot_colour(i);
    dl.line(p, q, Stroke{c, 2.2f * u});
    const float ah = 9.0f * u, aw = 4.5f * u;
    dl.polygon({{q.x + ux * 2 * u, q.y + uy * 2 * u},
                {q.x - ux * ah - uy * aw, q.y - uy * ah + ux * aw},
                {q.x - ux * ah + uy * aw, q.y - uy * ah - ux * aw}},
               c, std::nullopt);
  }
  // Robots: disk, heading, role outline, number.
  const float fs_num = 0.0145f * S;
  for (std::size_t i = 0; i < report.robots.size(); ++i) {
    const Point c = vp.to_px(now[i].pos);
    const auto it = decision.find(report.robots[i].id);
    role_ring(dl, c, r_px, it == decision.end() ? Role::free : it->second->role, u);
    dl.circle(c, r_px, robot_colour(i), Stroke{Rgba{40, 40, 40, 255}, 1.0f * u});
    const double h = deg_to_rad(now[i].heading_deg);
    // Screen y points down, arena y up: the heading's y component flips.
    const Point tip{c.x + static_cast<float>(std::cos(h)) * r_px * 0.92f,
                    c.y - static_cast<float>(std::sin(h)) * r_px * 0.92f};
    dl.line(c, tip, Stroke{Rgba{255, 255, 255, 255}, std::max(1.5f * u, 0.22f * r_px)});
    dl.text(std::to_string(report.robots[i].id), {c.x + r_px * 0.8f + 2 * u, c.y - r_px * 0.8f},
            fs_num, kInk);
  }
  // Contacts near t: red ring around the robots involved and the red mark at the point, fading
  // with the distance from the contact's time.
  for (const ContactView& ct : report.contacts) {
    const double d = std::abs(t - ct.t_s);
    if (d > window) continue;
    const float f = static_cast<float>(1.0 - 0.7 * d / window);
    Rgba red = kContactRed;
    red.a = static_cast<std::uint8_t>(255 * f);
    for (std::optional<int> id : {std::optional<int>(ct.a), ct.b}) {
      if (!id) continue;
      const int k = report.index_of(*id);
      if (k >= 0) {
        dl.circle(vp.to_px(now[static_cast<std::size_t>(k)].pos), r_px + 7.0f * u, std::nullopt,
                  Stroke{red, 4.0f * u});
      }
    }
    marks.contact(dl, vp.to_px(ct.point), f);
  }

  // Title and clock.
  const float fs_top = 0.019f * S;
  const float top_y = 0.040f * S;
  std::string title = report.scene + " \u00b7 " + report.planner + " \u00b7 strategy " +
                      std::to_string(report.strategy);
  const std::string clock = "t = " + fixed_text(t, 2) + " s \u00b7 interval " +
                            std::to_string(interval) +
                            " (\u0394T = " + tick_label(report.dt_s, 0.01) + " s)";
  const float clock_w = font.text_width(clock, fs_top);
  dl.text(title, {kSide * S, top_y}, fit(font, title, fs_top, S * (1 - 3 * kSide) - clock_w), kInk);
  dl.text(clock, {S * (1 - kSide), top_y}, fs_top, kInk, Anchor::right);

  // Legend bar: what the marks mean.
  float fs = 0.0145f * S;
  const std::string dmin = "d_min ring (" + tick_label(report.d_min_m, 0.01) + " m)";
  const std::vector<std::string> items = {"zero: keeps its plan", "partial: yields",
                                          "critical robot", dmin, "contact"};
  const float sym = 0.035f * S, gap = 0.022f * S;
  float total = 0;
  for (const auto& s : items) total += sym + font.text_width(s, fs) + gap;
  if (total > S * (1 - 2 * kSide)) fs *= S * (1 - 2 * kSide) / total, total = S * (1 - 2 * kSide);
  float x = (S - total) / 2;
  const float cy = S - 0.5f * kBottom * S + 0.006f * S;
  const float base = cy + font.cap_height(fs) / 2;
  const Rgba swatch{150, 150, 150, 255};
  const float lr = 0.0085f * S;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Point c{x + sym / 2, cy};
    switch (k) {
      case 0:
      case 1:
        role_ring(dl, c, lr, k == 0 ? Role::zero : Role::partial, u);
        dl.circle(c, lr, swatch, Stroke{Rgba{40, 40, 40, 255}, 1.0f * u});
        break;
      case 2:
        dl.line({c.x - sym / 2, c.y}, {c.x + sym / 2 - 8 * u, c.y}, Stroke{kGrey, 2.2f * u});
        dl.polygon({{c.x + sym / 2, c.y},
                    {c.x + sym / 2 - 9 * u, c.y - 4.5f * u},
                    {c.x + sym / 2 - 9 * u, c.y + 4.5f * u}},
                   kGrey, std::nullopt);
        break;
      case 3:
        dl.circle(c, lr * 1.4f, std::nullopt, Stroke{Rgba{90, 90, 90, 110}, 1.5f * u});
        break;
      default:
        marks.contact(dl, c, 1.0f);
    }
    dl.text(items[k], {x + sym + 0.006f * S, base}, fs, kInk);
    x += sym + font.text_width(items[k], fs) + gap;
  }
  return dl;
}

}  // namespace multinav::render
