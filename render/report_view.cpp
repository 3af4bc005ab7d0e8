// Validation of "multinav-report/1" reports: every field the renderer reads is checked once here
// (presence, type, finiteness, cross references), so drawing code can trust the ReportView.
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/json_input.hpp"

namespace multinav::render {
namespace {

using nlohmann::json;

/// The shared JSON reader plus what reports need: required keys by object path, nullable numbers,
/// and positions bounded for drawing.
class Checker : public JsonReader {
 public:
  using JsonReader::JsonReader;

  const json& key(const json& obj, const std::string& where, const char* name) const {
    return required(obj, name, sub(where, name));
  }
  static std::string sub(const std::string& where, const char* name) {
    return where.empty() ? std::string(name) : where + "." + name;
  }
  static std::string idx(const std::string& where, std::size_t i) {
    return where + "[" + std::to_string(i) + "]";
  }

  std::optional<double> number_or_null(const json& v, const std::string& field) const {
    if (v.is_null()) return std::nullopt;
    return number(v, field);
  }
  int integer(const json& v, const std::string& field) const {
    return static_cast<int>(
        integer_in(v, field, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
  Vec2 vec2(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 2) fail(field, "expected [x, y]");
    return {number(v[0], field + "[0]"), number(v[1], field + "[1]")};
  }
  /// A position in the arena's frame: finite, and within kMaxCoordinate (larger values are no
  /// run's output and would overflow pixel coordinates).
  double coordinate(const json& v, const std::string& field) const {
    const double d = number(v, field);
    if (std::abs(d) > kMaxCoordinate) {
      fail(field, out_of_range_problem("position " + number_text(d) + " m",
                                       "[-" + number_text(kMaxCoordinate) + ", " +
                                           number_text(kMaxCoordinate) + "] m"));
    }
    return d;
  }
  /// A number within [lo, hi] (`unit` for the message): what the viewer and the plots can
  /// represent, not only finite.
  double bounded(const json& v, const std::string& field, double lo, double hi,
                 const char* unit) const {
    const double d = number(v, field);
    if (d < lo || d > hi) {
      fail(field, out_of_range_problem(number_text(d) + unit, "[" + number_text(lo) + ", " +
                                                                  number_text(hi) + "]" + unit));
    }
    return d;
  }
  double time(const json& v, const std::string& field) const {
    return bounded(v, field, 0.0, kMaxReportTimeS, " s");
  }
  std::optional<double> time_or_null(const json& v, const std::string& field) const {
    if (v.is_null()) return std::nullopt;
    return time(v, field);
  }
  double heading(const json& v, const std::string& field) const {
    return bounded(v, field, -kMaxHeadingDeg, kMaxHeadingDeg, " deg");
  }
  Vec2 position(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 2) fail(field, "expected [x, y]");
    return {coordinate(v[0], field + "[0]"), coordinate(v[1], field + "[1]")};
  }
};

Role parse_role(const Checker& c, const std::string& s, const std::string& field) {
  if (const std::optional<Role> role = parse_role_name(s)) return *role;
  std::string names;
  for (std::string_view name : kRoleNames) names += (names.empty() ? "" : ", ") + std::string(name);
  c.fail(field, not_one_of_problem(s, names));
}

/// The model fields `obj` (at `where`) gives over `model`: each a number within the limits of
/// the parameter of its name (scenes/params.cpp), as a scene's robot or params would be checked.
RobotModel read_model(const Checker& c, const json& obj, const std::string& where,
                      RobotModel model) {
  Params limits;  // only for apply_param's range check of each value
  for (const RobotModelField& f : kRobotModelFields) {
    const auto it = obj.find(f.name);
    if (it == obj.end()) continue;
    const std::string field = where + "." + std::string(f.name);
    if (std::string problem = apply_param(limits, f.name, *it); !problem.empty()) {
      c.fail(field, problem);
    }
    model.*f.model = c.number(*it, field);
  }
  return model;
}

/// A robot's fields after its id (start, goal, outcome, model, path), at `w` in the report.
void parse_robot_fields(const Checker& c, const json& jr, const std::string& w,
                        const RobotModel& fleet, RobotReportView& rb) {
  rb.start = c.position(c.key(jr, w, "start"), w + ".start");
  rb.goal = c.position(c.key(jr, w, "goal"), w + ".goal");
  rb.reached = c.boolean(c.key(jr, w, "reached"), w + ".reached");
  rb.travel_time_s = c.time_or_null(c.key(jr, w, "travel_time_s"), w + ".travel_time_s");
  if (const auto it = jr.find("straight_line_time_s"); it != jr.end()) {
    // Not bounded: a robot with a tiny v_max has a huge straight-line time, which no one draws.
    rb.straight_line_time_s = c.number_or_null(*it, w + ".straight_line_time_s");
  }
  if (const auto it = jr.find("violations"); it != jr.end()) {
    rb.violations = c.integer(*it, w + ".violations");
  }
  // The report lists a robot's model fields only where they differ from the fleet's.
  rb.model = read_model(c, jr, w, fleet);
  const std::string pw = w + ".path";
  const json& path = c.array(c.key(jr, w, "path"), pw);
  if (path.empty()) c.fail(pw, "needs at least one sample");
  rb.path.reserve(path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    const std::string sw = Checker::idx(pw, k);
    const json& s = path[k];
    if (!s.is_array() || s.size() != 4) c.fail(sw, "expected [t_s, x_m, y_m, heading_deg]");
    PathSampleView ps;
    ps.t_s = c.time(s[0], sw + "[0]");
    ps.pos = {c.coordinate(s[1], sw + "[1]"), c.coordinate(s[2], sw + "[2]")};
    ps.heading_deg = c.heading(s[3], sw + "[3]");
    if (!rb.path.empty() && ps.t_s <= rb.path.back().t_s) {
      c.fail(sw + "[0]", "sample times must increase (" + std::to_string(ps.t_s) + " after " +
                             std::to_string(rb.path.back().t_s) + ")");
    }
    rb.path.push_back(ps);
  }
}

}  // namespace

int ReportView::index_of(int id) const {
  const auto it = index_by_id.find(id);
  return it == index_by_id.end() ? -1 : it->second;
}

ReportView parse_report(const json& r, const std::string& source) {
  const Checker c(source);
  c.object(r, "top level");
  ReportView v;
  v.source = source;
  c.format(r, kReportFormat);
  v.scene = c.string(c.key(r, "", "scene"), "scene");
  v.planner = c.string(c.key(r, "", "planner"), "planner");
  v.strategy = c.integer(c.key(r, "", "strategy"), "strategy");
  if (const auto it = r.find("preset"); it != r.end() && !it->is_null()) {
    v.preset = c.string(*it, "preset");
  }
  const Vec2 arena = c.vec2(c.key(r, "", "arena"), "arena");
  if (arena.x() <= 0 || arena.y() <= 0 || arena.x() > 1e6 || arena.y() > 1e6) {
    c.fail("arena", out_of_range_problem(
                        "sides " + number_text(arena.x()) + " x " + number_text(arena.y()) + " m",
                        "(0, 1e6]"));
  }
  v.arena_w = arena.x();
  v.arena_h = arena.y();

  const json& params = c.object(c.key(r, "", "params"), "params");
  v.dt_s = c.time(c.key(params, "params", "dt_s"), "params.dt_s");
  v.d_min_m = c.coordinate(c.key(params, "params", "d_min_m"), "params.d_min_m");
  c.key(params, "params", "radius_m");
  v.fleet_model = read_model(c, params, "params", RobotModel{});
  if (v.dt_s <= 0) c.fail("params.dt_s", "must be positive");
  if (v.d_min_m <= 0) c.fail("params.d_min_m", "must be positive");

  v.collision_free = c.boolean(c.key(r, "", "collision_free"), "collision_free");
  v.all_reached = c.boolean(c.key(r, "", "all_reached"), "all_reached");
  for (const char* name :
       {"total_travel_time_s", "min_clearance_m", "planning_cpu_s", "physics_cpu_s"}) {
    if (const auto it = r.find(name); it != r.end()) {
      const auto value = c.number_or_null(*it, name);
      if (std::string(name) == "total_travel_time_s") v.total_travel_time_s = value;
      if (std::string(name) == "min_clearance_m") v.min_clearance_m = value;
    }
  }
  const auto end_time = c.time_or_null(c.key(r, "", "end_time_s"), "end_time_s");

  const json& robots = c.array(c.key(r, "", "robots"), "robots");
  double last_sample = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string w = Checker::idx("robots", i);
    const json& jr = c.object(robots[i], w);
    RobotReportView rb;
    rb.id = c.integer(c.key(jr, w, "id"), w + ".id");
    if (!v.index_by_id.emplace(rb.id, static_cast<int>(i)).second)
      c.fail(w + ".id", "robot id " + std::to_string(rb.id) + " repeats");
    parse_robot_fields(c, jr, w, v.fleet_model, rb);
    last_sample = std::max(last_sample, rb.path.back().t_s);
    v.robots.push_back(std::move(rb));
  }
  v.end_time_s = end_time ? *end_time : last_sample;

  auto robot_ref = [&](const json& j, const std::string& field) {
    const int id = c.integer(j, field);
    if (!v.index_by_id.count(id))
      c.fail(field, "robot " + std::to_string(id) + " is not in the report");
    return id;
  };

  // A contact or the closest approach at `w`: time, robot a, b as `read_b` reads it, point.
  auto read_event = [&](const json& jc, const std::string& w, auto read_b) {
    ContactView e;
    e.t_s = c.time(c.key(jc, w, "t"), w + ".t");
    e.a = robot_ref(c.key(jc, w, "a"), w + ".a");
    e.b = read_b(c.key(jc, w, "b"), w + ".b");
    e.point = c.position(c.key(jc, w, "point"), w + ".point");
    return e;
  };
  // A contact's b is a robot or the wall (no robot).
  const auto robot_or_wall = [&](const json& b, const std::string& w) -> std::optional<int> {
    if (!b.is_string()) return robot_ref(b, w);
    if (b.get<std::string>() != "wall") {
      c.fail(w, "expected a robot id or \"wall\", got \"" + b.get<std::string>() + "\"");
    }
    return std::nullopt;
  };
  const json& contacts = c.array(c.key(r, "", "contacts"), "contacts");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string w = Checker::idx("contacts", i);
    v.contacts.push_back(read_event(c.object(contacts[i], w), w, robot_or_wall));
  }
  if (const auto it = r.find("closest_approach"); it != r.end() && !it->is_null()) {
    const std::string w = "closest_approach";
    v.closest_approach = read_event(c.object(*it, w), w, robot_ref);
  }

  // Stuck robots: each a robot of the report that did not arrive, listed once; behind it other
  // robots of the report, each once.
  if (const auto it = r.find("stuck"); it != r.end()) {
    const json& stuck = c.array(*it, "stuck");
    std::unordered_set<int> listed;
    for (std::size_t i = 0; i < stuck.size(); ++i) {
      const std::string w = Checker::idx("stuck", i);
      const json& js = c.object(stuck[i], w);
      StuckView s;
      s.id = robot_ref(c.key(js, w, "id"), w + ".id");
      if (!listed.insert(s.id).second) {
        c.fail(w + ".id", "robot " + std::to_string(s.id) + " is listed twice");
      }
      if (v.robots[v.index_of(s.id)].reached) {
        c.fail(w + ".id", "robot " + std::to_string(s.id) + " reached its goal");
      }
      s.position = c.position(c.key(js, w, "position"), w + ".position");
      s.since_s = c.time(c.key(js, w, "since_s"), w + ".since_s");
      if (s.since_s > v.end_time_s) {
        c.fail(w + ".since_s",
               out_of_range_problem(number_text(s.since_s) + " s",
                                    "[0, end_time_s = " + number_text(v.end_time_s) + "] s"));
      }
      const std::string bw = w + ".behind";
      const json& behind = c.array(c.key(js, w, "behind"), bw);
      for (std::size_t k = 0; k < behind.size(); ++k) {
        const std::string kw = Checker::idx(bw, k);
        const int id = robot_ref(behind[k], kw);
        if (id == s.id) c.fail(kw, "a robot is not behind itself");
        if (std::find(s.behind.begin(), s.behind.end(), id) != s.behind.end()) {
          c.fail(kw, "robot " + std::to_string(id) + " is listed twice");
        }
        s.behind.push_back(id);
      }
      v.stuck.push_back(std::move(s));
    }
  }

  const json& decisions = c.array(c.key(r, "", "decisions"), "decisions");
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const std::string w = Checker::idx("decisions", i);
    const json& jd = c.object(decisions[i], w);
    DecisionView d;
    d.interval = c.integer(c.key(jd, w, "interval"), w + ".interval");
    d.round = c.integer(c.key(jd, w, "round"), w + ".round");
    if (d.interval < 0) c.fail(w + ".interval", "must not be negative");
    if (d.round < 0) c.fail(w + ".round", "must not be negative");
    d.robot = robot_ref(c.key(jd, w, "robot"), w + ".robot");
    const json& crit = c.key(jd, w, "critical");
    if (!crit.is_null()) d.critical = robot_ref(crit, w + ".critical");
    d.role = parse_role(c, c.string(c.key(jd, w, "role"), w + ".role"), w + ".role");
    auto optional_number = [&](const char* name) -> std::optional<double> {
      const auto it = jd.find(name);
      if (it == jd.end()) return std::nullopt;
      return c.number_or_null(*it, Checker::sub(w, name));
    };
    d.distance_m = optional_number("distance_m");
    d.angle_deg = optional_number("angle_deg");
    d.deviation_deg = optional_number("deviation_deg");
    d.accel = optional_number("accel");
    v.decisions.push_back(d);
  }
  return v;
}

ReportView load_report(const std::string& path) {
  return parse_report(JsonReader(path).parse(read_text_file(path, kMaxInputBytes)), path);
}

PathSampleView sample_at(const RobotReportView& robot, double t_s) {
  const auto& p = robot.path;
  if (t_s <= p.front().t_s) return p.front();
  if (t_s >= p.back().t_s) return p.back();
  const auto it = std::upper_bound(p.begin(), p.end(), t_s,
                                   [](double t, const PathSampleView& s) { return t < s.t_s; });
  const PathSampleView& b = *it;
  const PathSampleView& a = *(it - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  PathSampleView s;
  s.t_s = t_s;
  s.pos = a.pos + f * (b.pos - a.pos);
  // Interpolate the heading the short way round.
  const double dh = std::remainder(b.heading_deg - a.heading_deg, 360.0);
  s.heading_deg = a.heading_deg + f * dh;
  return s;
}

}  // namespace multinav::render
