// The HTML viewer: turns a validated report into the page's compact data and inlines it, with the
// page's code, into page.html.
#include "render/viewer/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "render/viewer/viewer_assets.hpp"
#include "scenes/file_io.hpp"

namespace multinav::viewer {
namespace {

using nlohmann::json;

/// Rounds to a multiple of `step`; nlohmann writes the shortest text that reads back the same
/// double, so a rounded value costs only its significant digits.
double round_to(double v, double step) {
  return std::round(v / step) * step;
}

json rounded_or_null(const std::optional<double>& v, double step) {
  return v ? json(round_to(*v, step)) : json(nullptr);
}

json point(const Vec2& p) {
  return json::array({round_to(p.x(), 1e-4), round_to(p.y(), 1e-4)});
}

/// Whether every sample strictly between `first` and `last` lies, within the tolerances, where
/// interpolating those two puts it (the page interpolates exactly so, headings the short way).
bool interpolates(const std::vector<render::PathSample>& path, std::size_t first,
                  std::size_t last) {
  const render::PathSample& a = path[first];
  const render::PathSample& b = path[last];
  const double dh = std::remainder(b.heading_deg - a.heading_deg, 360.0);
  for (std::size_t i = first + 1; i < last; ++i) {
    const double f = (path[i].t_s - a.t_s) / (b.t_s - a.t_s);
    const Vec2 p = a.pos + f * (b.pos - a.pos);
    if ((p - path[i].pos).cwiseAbs().maxCoeff() > kPositionTolerance_m) return false;
    const double h = a.heading_deg + f * dh;
    if (std::abs(std::remainder(h - path[i].heading_deg, 360.0)) > kHeadingTolerance_deg) {
      return false;
    }
  }
  return true;
}

/// Replaces every occurrence of `token` in `text` once; throws if it is missing (a broken page
/// template must fail the build's tests, not produce an empty page).
void fill(std::string& text, std::string_view token, std::string_view value) {
  const std::size_t at = text.find(token);
  if (at == std::string::npos) {
    throw std::logic_error("viewer page template lacks " + std::string(token));
  }
  text.replace(at, token.size(), value);
}

}  // namespace

std::vector<std::size_t> kept_samples(const std::vector<render::PathSample>& path) {
  // Greedy: from each kept sample, reach as far as interpolation stays exact. Stretches are capped
  // so a long wait costs O(cap) checks per sample, not O(length).
  constexpr std::size_t kMaxStretch = 256;
  std::vector<std::size_t> kept;
  if (path.empty()) return kept;
  std::size_t anchor = 0;
  kept.push_back(0);
  while (anchor + 1 < path.size()) {
    std::size_t end = anchor + 1;
    while (end + 1 < path.size() && end + 1 - anchor <= kMaxStretch &&
           interpolates(path, anchor, end + 1)) {
      ++end;
    }
    kept.push_back(end);
    anchor = end;
  }
  return kept;
}

std::string viewer_data_json(const render::ReportView& report) {
  json data;
  data["format"] = "multinav-viewer-data/1";
  data["source"] = report.source;
  data["scene"] = report.scene;
  data["planner"] = report.planner;
  data["strategy"] = report.strategy;
  data["preset"] = report.preset;
  data["arena"] = {report.arena_w, report.arena_h};
  data["dt_s"] = report.dt_s;
  data["d_min_m"] = report.d_min_m;
  data["radius_m"] = report.radius_m;
  data["collision_free"] = report.collision_free;
  data["all_reached"] = report.all_reached;
  data["total_travel_time_s"] = rounded_or_null(report.total_travel_time_s, 1e-3);
  data["min_clearance_m"] = rounded_or_null(report.min_clearance_m, 1e-4);
  data["end_time_s"] = report.end_time_s;

  json robots = json::array();
  for (const render::RobotView& r : report.robots) {
    // Samples flattened as t, x, y, heading: a quarter of the brackets and commas.
    json samples = json::array();
    for (const std::size_t i : kept_samples(r.path)) {
      const render::PathSample& s = r.path[i];
      samples.push_back(round_to(s.t_s, 1e-6));
      samples.push_back(round_to(s.pos.x(), 1e-4));
      samples.push_back(round_to(s.pos.y(), 1e-4));
      samples.push_back(round_to(s.heading_deg, 1e-2));
    }
    robots.push_back({{"id", r.id},
                      {"start", point(r.start)},
                      {"goal", point(r.goal)},
                      {"reached", r.reached},
                      {"travel_time_s", rounded_or_null(r.travel_time_s, 1e-3)},
                      {"straight_line_time_s", rounded_or_null(r.straight_line_time_s, 1e-3)},
                      {"violations", r.violations ? json(*r.violations) : json(nullptr)},
                      {"path", std::move(samples)}});
  }
  data["robots"] = std::move(robots);

  json contacts = json::array();
  for (const render::ContactView& c : report.contacts) {
    contacts.push_back({round_to(c.t_s, 1e-4), c.a, c.b ? json(*c.b) : json(nullptr),
                        round_to(c.point.x(), 1e-4), round_to(c.point.y(), 1e-4)});
  }
  data["contacts"] = std::move(contacts);
  if (report.closest_approach) {
    const render::ContactView& c = *report.closest_approach;
    data["closest_approach"] = {round_to(c.t_s, 1e-4), c.a, c.b ? json(*c.b) : json(nullptr),
                                round_to(c.point.x(), 1e-4), round_to(c.point.y(), 1e-4)};
  } else {
    data["closest_approach"] = nullptr;
  }

  // Rows [interval, round, robot, critical, distance, angle, deviation, accel, role], rounded to
  // the precision the decision table shows; role 0 free, 1 zero, 2 partial.
  json decisions = json::array();
  for (const render::DecisionView& d : report.decisions) {
    decisions.push_back({d.interval, d.round, d.robot,
                         d.critical ? json(*d.critical) : json(nullptr),
                         rounded_or_null(d.distance_m, 1e-3), rounded_or_null(d.angle_deg, 1e-2),
                         rounded_or_null(d.deviation_deg, 1e-2), rounded_or_null(d.accel, 1e-4),
                         static_cast<int>(d.role)});
  }
  data["decisions"] = std::move(decisions);

  std::string text = data.dump();
  // '<' only occurs inside JSON strings, where \u003c means the same: no "</script>" in a scene
  // name can end the data block early.
  std::string escaped;
  escaped.reserve(text.size());
  for (const char ch : text) {
    if (ch == '<') {
      escaped += "\\u003c";
    } else {
      escaped += ch;
    }
  }
  return escaped;
}

std::string viewer_html(const render::ReportView& report) {
  std::string page(page_html());
  // The code first: the data may be large, and must not be searched for the other tokens.
  fill(page, "/*@viewer.css@*/", viewer_css());
  fill(page, "/*@viewer.js@*/", viewer_js());
  fill(page, "@viewer-data@", viewer_data_json(report));
  return page;
}

void write_viewer(const render::ReportView& report, const std::string& out_path) {
  write_file_atomic(out_path, viewer_html(report));
}

}  // namespace multinav::viewer
