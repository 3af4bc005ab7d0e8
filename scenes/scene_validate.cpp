// Scene geometry against each robot's model: arena, wall clearance, overlaps, speeds.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "scenes/foundation/json_input.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/foundation/point_grid.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

std::string point_text(const Vec2& p) {
  // Appended piece by piece: gcc 12 reports a false -Wrestrict on "(" + std::string(...).
  std::string out = "(";
  out += number_text(p.x());
  out += ", ";
  out += number_text(p.y());
  out += ")";
  return out;
}

[[noreturn]] void fail(const std::string& source, const std::string& where,
                       const std::string& problem) {
  throw SceneError(source, where, problem);
}

/// A start or goal must lie in the arena with its centre at least 2 of the robot's radii from every
/// wall: the disk then fits with a radius to spare, so no robot begins or parks in contact with a
/// wall.
void check_position(const Vec2& p, const char* what, const Scene& scene, const RobotModel& model,
                    const std::string& source, const std::string& where) {
  const std::string field = where + ": " + what;
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) fail(source, field, "not a finite point");
  const std::string arena =
      number_text(scene.arena_w) + " x " + number_text(scene.arena_h) + " m arena";
  if (p.x() < 0.0 || p.x() > scene.arena_w || p.y() < 0.0 || p.y() > scene.arena_h) {
    fail(source, field, point_text(p) + " is outside the " + arena);
  }
  const double margin = 2.0 * model.radius_m;
  if (p.x() < margin || p.x() > scene.arena_w - margin || p.y() < margin ||
      p.y() > scene.arena_h - margin) {
    fail(source, field,
         point_text(p) + " is closer than 2 * radius_m = " + number_text(margin) +
             " m to a wall of the " + arena);
  }
}

}  // namespace

std::string arena_side_allowed() {
  return "(0, " + options::limit_text(kMaxArenaSideM) + "]";
}

void validate_scene(const Scene& scene, const Params& params, const std::string& source) {
  if (const std::string problem = check_params(params); !problem.empty()) {
    fail(source, "params", problem);
  }
  for (const double side : {scene.arena_w, scene.arena_h}) {
    if (!(side > 0.0 && side <= kMaxArenaSideM)) {
      fail(source, "arena",
           "side " + number_text(side) + " m is out of range " + arena_side_allowed());
    }
  }
  if (scene.robots.empty()) fail(source, "robots", "empty: a scene needs at least one robot");
  if (scene.robots.size() > kMaxRobots) {
    fail(source, "robots",
         std::to_string(scene.robots.size()) + " robots, more than the limit of " +
             std::to_string(kMaxRobots));
  }

  const std::vector<RobotModel> models = robot_models(scene, params, source);
  std::unordered_map<int, std::size_t> index_of_id;
  index_of_id.reserve(scene.robots.size());
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    if (r.id < 0) {
      fail(source, "robot at index " + std::to_string(i),
           "id " + std::to_string(r.id) + " is out of range [0, 2^31)");
    }
    const std::string where = "robot " + std::to_string(r.id);
    if (const auto [it, inserted] = index_of_id.emplace(r.id, i); !inserted) {
      fail(source, where + " (index " + std::to_string(i) + ")",
           "duplicate id, also used by the robot at index " + std::to_string(it->second));
    }
    const RobotModel& model = models[i];
    check_position(r.start, "start", scene, model, source, where);
    check_position(r.goal, "goal", scene, model, source, where);
    if (!std::isfinite(r.heading_deg)) fail(source, where + ": heading_deg", "not a finite number");
    if (!(r.speed >= 0.0 && r.speed <= model.v_max)) {
      fail(source, where + ": speed",
           number_text(r.speed) + " m/s is out of range [0, v_max = " + number_text(model.v_max) +
               "]");
    }
  }

  // Overlaps, with a hash grid (never all pairs: scenes reach kMaxRobots). Every robot is checked
  // against the ones before it, so the message names the later robot of the first bad pair. Two
  // disks touch at r_i + r_j; a cell of twice the largest radius holds every pair that could.
  double largest_radius = 0.0;
  for (const RobotModel& m : models) largest_radius = std::max(largest_radius, m.radius_m);
  detail::PointGrid starts(2.0 * largest_radius, scene.robots.size());
  detail::PointGrid goals(2.0 * largest_radius, scene.robots.size());
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    const std::string where = "robot " + std::to_string(r.id);
    const double r_i = models[i].radius_m;
    auto contact_text = [&](int j) {
      const double r_j = models[static_cast<std::size_t>(j)].radius_m;
      return r_i == r_j ? "2 * radius_m = " + number_text(2.0 * r_i)
                        : "r_i + r_j = " + number_text(r_i + r_j);
    };
    auto closer_than_contact = [&](const Vec2& p) {
      return [&, p](int j, const Vec2& q) {
        const double contact = r_i + models[static_cast<std::size_t>(j)].radius_m;
        return (q - p).squaredNorm() < contact * contact;
      };
    };
    if (const int j = starts.find_first(r.start, closer_than_contact(r.start)); j >= 0) {
      const RobotSpec& other = scene.robots[static_cast<std::size_t>(j)];
      fail(source, where + ": start",
           "overlaps the start of robot " + std::to_string(other.id) + " (centres " +
               number_text((r.start - other.start).norm()) + " m apart, less than " +
               contact_text(j) + " m)");
    }
    if (const int j = goals.find_first(r.goal, closer_than_contact(r.goal)); j >= 0) {
      const RobotSpec& other = scene.robots[static_cast<std::size_t>(j)];
      fail(source, where + ": goal",
           "too close to the goal of robot " + std::to_string(other.id) + " (centres " +
               number_text((r.goal - other.goal).norm()) + " m apart, less than " +
               contact_text(j) + " m): both robots could not be parked");
    }
    starts.insert(static_cast<int>(i), r.start);
    goals.insert(static_cast<int>(i), r.goal);
  }
}

}  // namespace multinav
