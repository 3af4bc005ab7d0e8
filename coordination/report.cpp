#include "coordination/report.hpp"

#include <cmath>
#include <limits>

#include "coordination/result_fields.hpp"

namespace multinav {
namespace {

// Path samples are rounded (0.1 mm, 0.01 deg) to keep reports small; results keep full precision.
double round_to(double value, double unit) {
  return std::round(value / unit) * unit;
}

nlohmann::json point(const Vec2& p) {
  return nlohmann::json::array({p.x(), p.y()});
}

}  // namespace

nlohmann::json report_to_json(const Scene& scene, const Params& params, const ReportHeader& header,
                              const RunResult& result) {
  using nlohmann::json;
  json report = json::object();
  report["format"] = kReportFormat;
  report["scene"] = scene.name;
  report["arena"] = json::array({scene.arena_w, scene.arena_h});
  report["planner"] = header.planner;
  report["strategy"] = static_cast<int>(header.strategy);
  report["preset"] = std::string(preset_name(header.preset));
  report["params"] = params_to_json(params, header.planner);
  for (const ResultField& field : result_fields()) {
    if (field.has(kInReport) && result_written(field, result)) {
      report[std::string(field.name)] = result_json(field, result, header.timings);
    }
  }
  // Where the closest approach was: not a summary number, and robots named by their ids.
  report["closest_approach"] = result.closest.a >= 0
                                   ? json{{"t", result.closest.t},
                                          {"a", scene.robots[result.closest.a].id},
                                          {"b", scene.robots[result.closest.b].id},
                                          {"distance_m", result.closest.distance},
                                          {"point", point(result.closest.point)}}
                                   : json(nullptr);

  json robots = json::array();
  const RobotModel fleet = default_robot_model(params);
  for (std::size_t i = 0; i < result.robots.size(); ++i) {
    const RobotResult& r = result.robots[i];
    json path = json::array();
    for (const PathSample& s : r.path) {
      path.push_back({round_to(s.t, 1e-6), round_to(s.x, 1e-4), round_to(s.y, 1e-4),
                      round_to(s.heading_deg, 1e-2)});
    }
    robots.push_back({{"id", r.id},
                      {"start", point(scene.robots[i].start)},
                      {"goal", point(scene.robots[i].goal)},
                      {"reached", r.reached},
                      {"travel_time_s", r.travel_time_s},
                      {"straight_line_time_s", r.straight_line_time_s},
                      {"intervals", r.intervals},
                      {"t_rem_s", r.t_rem_s},
                      {"violations", r.violations},
                      {"path", std::move(path)}});
    // A robot's model fields where they differ from the fleet's (the report's params): a uniform
    // fleet's report reads as it always did, and setting a default explicitly changes nothing.
    for (const RobotModelField& f : kRobotModelFields) {
      if (r.model.*f.model != fleet.*f.model) robots.back()[std::string(f.name)] = r.model.*f.model;
    }
  }
  report["robots"] = std::move(robots);

  auto id_of = [&](int index) { return scene.robots[index].id; };
  json contacts = json::array();
  for (const ContactEvent& c : result.contacts) {
    contacts.push_back({{"t", c.t},
                        {"a", id_of(c.a)},
                        {"b", c.b == ContactEvent::kWall ? json("wall") : json(id_of(c.b))},
                        {"point", point(c.point)}});
  }
  report["contacts"] = std::move(contacts);

  json decisions = json::array();
  for (const Decision& d : result.decisions) {
    decisions.push_back({{"interval", d.interval},
                         {"round", d.round},
                         {"robot", id_of(d.robot)},
                         {"critical", d.critical >= 0 ? json(id_of(d.critical)) : json(nullptr)},
                         {"distance_m", d.distance_m},
                         {"angle_deg", rad_to_deg(d.angle_rad)},
                         {"deviation_deg", rad_to_deg(d.deviation_rad)},
                         {"accel", d.accel},
                         {"role", std::string(kRoleNames[static_cast<std::size_t>(d.role)])}});
  }
  report["decisions"] = std::move(decisions);
  return report;
}

std::string report_text(const nlohmann::json& report) {
  // One top-level key per line, and one array element per line for the long arrays, so reports
  // diff and grep well; everything else compact.
  std::string out = "{\n";
  bool first = true;
  for (auto it = report.begin(); it != report.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += " ";
    out += nlohmann::json(it.key()).dump();
    out += ": ";
    if (it->is_array() &&
        (it.key() == "robots" || it.key() == "contacts" || it.key() == "decisions")) {
      out += "[";
      for (std::size_t k = 0; k < it->size(); ++k) {
        out += k == 0 ? "\n  " : ",\n  ";
        out += (*it)[k].dump();
      }
      out += it->empty() ? "]" : "\n ]";
    } else {
      out += it->dump();
    }
  }
  out += "\n}\n";
  return out;
}

}  // namespace multinav
