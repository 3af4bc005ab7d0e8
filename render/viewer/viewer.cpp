// The HTML viewer: turns a validated report into the page's compact data and inlines it, with the
// page's code, into page.html.
#include "render/viewer/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <zlib.h>
#include <nlohmann/json.hpp>

#include "coordination/report_format.hpp"
#include "render/palette.hpp"
#include "render/viewer/viewer_assets.hpp"
#include "scenes/foundation/file_io.hpp"

namespace multinav::viewer {
namespace {

using nlohmann::json;

/// Rounds to `decimals` decimal places. Dividing by the power of ten (not multiplying by its
/// inverse) gives the double nearest the decimal, which nlohmann writes as its shortest text, so a
/// rounded value costs only its significant digits.
double round_to(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

json rounded_or_null(const std::optional<double>& v, int decimals) {
  return v ? json(round_to(*v, decimals)) : json(nullptr);
}

json point(const Vec2& p) {
  return json::array({round_to(p.x(), 4), round_to(p.y(), 4)});
}

/// The coarsest time unit (1 s down to 1 us, the report's rounding) in which every kept sample
/// time is a whole number: 0.01 s for the usual 0.25 s sampling.
int time_decimals(const render::ReportView& report,
                  const std::vector<std::vector<std::size_t>>& kept) {
  for (int decimals = 0; decimals < 6; ++decimals) {
    bool whole = true;
    for (std::size_t r = 0; r < report.robots.size() && whole; ++r) {
      for (const std::size_t i : kept[r]) {
        const double t = report.robots[r].path[i].t_s;
        if (std::abs(round_to(t, decimals) - t) > 1e-9) {
          whole = false;
          break;
        }
      }
    }
    if (whole) return decimals;
  }
  return 6;
}

/// Base64 (RFC 4648, with padding).
std::string base64(const unsigned char* bytes, std::size_t size) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) |
                            (i + 1 < size ? std::uint32_t{bytes[i + 1]} << 8 : 0u) |
                            (i + 2 < size ? std::uint32_t{bytes[i + 2]} : 0u);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < size ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[n & 63] : '=';
  }
  return out;
}

/// Whether every sample strictly between `first` and `last` lies, within the tolerances, where
/// interpolating those two puts it (the page interpolates exactly so, headings the short way).
bool interpolates(const std::vector<render::PathSampleView>& path, std::size_t first,
                  std::size_t last) {
  const render::PathSampleView& a = path[first];
  const render::PathSampleView& b = path[last];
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

/// A robot model's fields (scenes/robot_model.hpp), each only where it differs from `base`'s (all
/// of them for no base): the page's fleet model, and each robot's own over it, as in the report.
json model_json(const RobotModel& model, const RobotModel* base) {
  json out = json::object();
  for (const RobotModelField& f : kRobotModelFields) {
    if (!base || model.*f.model != base->*f.model) out[std::string(f.name)] = model.*f.model;
  }
  return out;
}

/// Replaces every occurrence of `token` in `text` once; throws if it is missing (a broken page
/// template must fail the build's tests, not produce an empty page).
void fill_slot(std::string& text, std::string_view token, std::string_view value) {
  const std::size_t at = text.find(token);
  if (at == std::string::npos) {
    throw std::logic_error("viewer page template lacks " + std::string(token));
  }
  text.replace(at, token.size(), value);
}

}  // namespace

std::string compressed_base64(std::string_view text) {
  // zlib format, which the page inflates with the browser's DecompressionStream("deflate").
  uLongf size = compressBound(static_cast<uLong>(text.size()));
  std::vector<unsigned char> packed(size);
  if (compress2(packed.data(), &size, reinterpret_cast<const Bytef*>(text.data()),
                static_cast<uLong>(text.size()), Z_BEST_COMPRESSION) != Z_OK) {
    throw std::runtime_error("viewer: zlib could not compress the page's data");
  }
  return base64(packed.data(), size);
}

std::vector<std::size_t> kept_samples(const std::vector<render::PathSampleView>& path) {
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
  data["model"] = model_json(report.fleet_model, nullptr);
  data["collision_free"] = report.collision_free;
  data["all_reached"] = report.all_reached;
  data["total_travel_time_s"] = rounded_or_null(report.total_travel_time_s, 3);
  data["min_clearance_m"] = rounded_or_null(report.min_clearance_m, 4);
  data["end_time_s"] = report.end_time_s;

  std::vector<std::vector<std::size_t>> kept;
  for (const render::RobotReportView& r : report.robots) kept.push_back(kept_samples(r.path));
  // Paths as whole numbers of these units (time, metres, degrees), each sample the difference
  // from the one before, flattened as t, x, y, heading: short numbers, few brackets.
  const int t_decimals = time_decimals(report, kept);
  data["path_decimals"] = {t_decimals, 4, 2};
  json robots = json::array();
  for (std::size_t ri = 0; ri < report.robots.size(); ++ri) {
    const render::RobotReportView& r = report.robots[ri];
    json samples = json::array();
    std::int64_t previous[4] = {0, 0, 0, 0};
    for (const std::size_t i : kept[ri]) {
      const render::PathSampleView& s = r.path[i];
      const std::int64_t now[4] = {std::llround(s.t_s * std::pow(10.0, t_decimals)),
                                   std::llround(s.pos.x() * 1e4), std::llround(s.pos.y() * 1e4),
                                   std::llround(s.heading_deg * 1e2)};
      for (int k = 0; k < 4; ++k) {
        samples.push_back(now[k] - previous[k]);
        previous[k] = now[k];
      }
    }
    robots.push_back({{"id", r.id},
                      {"start", point(r.start)},
                      {"goal", point(r.goal)},
                      {"reached", r.reached},
                      {"travel_time_s", rounded_or_null(r.travel_time_s, 3)},
                      {"straight_line_time_s", rounded_or_null(r.straight_line_time_s, 3)},
                      {"violations", r.violations ? json(*r.violations) : json(nullptr)},
                      {"model", model_json(r.model, &report.fleet_model)},
                      {"path", std::move(samples)}});
  }
  data["robots"] = std::move(robots);

  // The robots stuck at the end: [id, x, y, since_s, [ids behind]] each.
  json stuck = json::array();
  for (const render::StuckView& st : report.stuck) {
    stuck.push_back({st.id, round_to(st.position.x(), 4), round_to(st.position.y(), 4),
                     round_to(st.since_s, 4), st.behind});
  }
  data["stuck"] = std::move(stuck);

  json contacts = json::array();
  for (const render::ContactView& c : report.contacts) {
    contacts.push_back({round_to(c.t_s, 4), c.a, c.b ? json(*c.b) : json(nullptr),
                        round_to(c.point.x(), 4), round_to(c.point.y(), 4)});
  }
  data["contacts"] = std::move(contacts);
  if (report.closest_approach) {
    const render::ContactView& c = *report.closest_approach;
    data["closest_approach"] = {round_to(c.t_s, 4), c.a, c.b ? json(*c.b) : json(nullptr),
                                round_to(c.point.x(), 4), round_to(c.point.y(), 4)};
  } else {
    data["closest_approach"] = nullptr;
  }

  // One array per field (interval, round, robot, critical, distance_m, angle_deg, deviation_deg,
  // accel, role: the role's index in kRoleNames, which the page gets in its tables), which
  // compresses better than rows; numbers rounded to the precision the decision table shows.
  json decisions = json::object();
  const char* fields[] = {"interval",  "round",         "robot", "critical", "distance_m",
                          "angle_deg", "deviation_deg", "accel", "role"};
  for (const char* field : fields) decisions[field] = json::array();
  for (const render::DecisionView& d : report.decisions) {
    decisions["interval"].push_back(d.interval);
    decisions["round"].push_back(d.round);
    decisions["robot"].push_back(d.robot);
    decisions["critical"].push_back(d.critical ? json(*d.critical) : json(nullptr));
    decisions["distance_m"].push_back(rounded_or_null(d.distance_m, 2));
    decisions["angle_deg"].push_back(rounded_or_null(d.angle_deg, 1));
    decisions["deviation_deg"].push_back(rounded_or_null(d.deviation_deg, 1));
    decisions["accel"].push_back(rounded_or_null(d.accel, 3));
    decisions["role"].push_back(static_cast<int>(d.role));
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

std::string viewer_tables_json() {
  json palette = json::array();
  for (const std::uint32_t rgb : render::kRobotPaletteHex) palette.push_back(render::css_hex(rgb));
  json roles = json::array();
  for (const std::string_view name : kRoleNames) roles.push_back(name);
  json meanings = json::array();
  for (const std::string_view meaning : kRoleMeanings) meanings.push_back(meaning);
  // The model's fields in order, with the units of the parameters of their names.
  json model_fields = json::array();
  const std::span<const ParamInfo> params = param_table();
  for (const RobotModelField& f : kRobotModelFields) {
    const auto info = std::find_if(params.begin(), params.end(),
                                   [&](const ParamInfo& p) { return p.name == f.name; });
    if (info == params.end()) throw std::logic_error("no parameter " + std::string(f.name));
    model_fields.push_back({{"name", f.name}, {"unit", info->unit}, {"doc", info->doc}});
  }
  return json{{"palette", std::move(palette)},
              {"model_fields", std::move(model_fields)},
              {"line_styles", render::kLineStyleCount},
              {"contact", render::css_hex(render::kContactRedHex)},
              {"stuck", render::css_hex(render::kStuckPurpleHex)},
              {"roles", std::move(roles)},
              {"role_meanings", std::move(meanings)}}
      .dump();
}

std::string viewer_html(const render::ReportView& report) {
  std::string page(page_html());
  // The code first: the data may be large, and must not be searched for the other tokens.
  for (const PageAsset& asset : page_assets()) {
    fill_slot(page, "/*@" + std::string(asset.name) + "@*/", asset.text);
  }
  fill_slot(page, "@viewer-tables@", viewer_tables_json());
  fill_slot(page, "@viewer-data@", compressed_base64(viewer_data_json(report)));
  return page;
}

void write_viewer(const render::ReportView& report, const std::string& out_path) {
  write_file_atomic(out_path, viewer_html(report));
}

}  // namespace multinav::viewer
