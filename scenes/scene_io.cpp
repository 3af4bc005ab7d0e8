// Scene files: parsing (syntax, keys, types, finiteness), parameter resolution and writing.
// Geometry is checked in scene_validate.cpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "scenes/file_io.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

/// Deeper documents are rejected; a scene needs 4 levels, and nlohmann's DOM is recursive in
/// places, so a hostile 100000-deep file must stop early rather than exhaust the stack.
constexpr int kMaxJsonDepth = 64;

constexpr std::array<std::string_view, 4> kTopKeys{"name", "arena", "params", "robots"};
constexpr std::array<std::string_view, 5> kRobotKeys{"id", "start", "goal", "heading_deg", "speed"};
constexpr std::size_t kMaxNameBytes = 256;

[[noreturn]] void fail(const std::string& source, const std::string& where,
                       const std::string& problem) {
  throw SceneError(source + ": " + where + ": " + problem);
}

std::string number_text(double v) {
  return json(v).dump();
}

std::string type_text(const json& value) {
  if (value.is_number_float()) return "a non-integer number";
  if (value.is_number()) return "an integer";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_null()) return "null";
  if (value.is_array()) return "an array";
  return "an object";
}

template <std::size_t N>
std::string key_list(const std::array<std::string_view, N>& keys) {
  std::string out;
  for (std::string_view k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

template <std::size_t N>
void reject_unknown_keys(const json& object, const std::array<std::string_view, N>& allowed,
                         const std::string& source, const std::string& where) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (std::string_view k : allowed) known = known || key == k;
    if (!known) {
      fail(source, where, "unknown key \"" + key + "\" (allowed keys: " + key_list(allowed) + ")");
    }
  }
}

/// Parses with nlohmann's callback parser, which builds the document without recursion, and
/// stops at the first level beyond kMaxJsonDepth or the first repeated key in an object (which
/// nlohmann would otherwise resolve silently to the last value).
json parse_json(const std::string& text, const std::string& source) {
  std::vector<std::unordered_set<std::string>> open_objects;
  const json::parser_callback_t check = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // `depth` counts the containers already open around this one.
        if (depth >= kMaxJsonDepth) {
          throw SceneError(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                           " levels");
        }
        if (event == json::parse_event_t::object_start) open_objects.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!open_objects.empty()) open_objects.pop_back();
        break;
      case json::parse_event_t::key:
        if (!open_objects.empty() &&
            !open_objects.back().insert(parsed.get<std::string>()).second) {
          throw SceneError(source + ": duplicate key \"" + parsed.get<std::string>() +
                           "\" in a JSON object");
        }
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text, check, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    throw SceneError(source + ": invalid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  }
}

double read_number(const json& value, const std::string& source, const std::string& where) {
  if (!value.is_number()) fail(source, where, "expected a number, got " + type_text(value));
  const double v = value.get<double>();
  // JSON has no NaN or infinity, but nlohmann turns an overflowing literal such as 1e999 into inf.
  if (!std::isfinite(v)) fail(source, where, "not a finite number");
  return v;
}

Vec2 read_point(const json& value, const std::string& source, const std::string& where) {
  if (!value.is_array() || value.size() != 2) {
    const std::string got = value.is_array()
                                ? "an array of " + std::to_string(value.size()) + " elements"
                                : type_text(value);
    fail(source, where, "expected an array [x, y] of 2 numbers, got " + got);
  }
  return Vec2(read_number(value[0], source, where + "[0]"),
              read_number(value[1], source, where + "[1]"));
}

const json& require(const json& object, std::string_view key, const std::string& source,
                    const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) fail(source, where, "missing key \"" + std::string(key) + "\"");
  return *it;
}

/// The robot's id, or a SceneError naming the robot by its index.
int read_id(const json& robot, std::size_t index, const std::string& source) {
  const std::string where = "robot at index " + std::to_string(index);
  const json& id = require(robot, "id", source, where);
  if (!id.is_number_integer() && !id.is_number_unsigned()) {
    fail(source, where + ": id", "expected an integer id, got " + type_text(id));
  }
  constexpr std::int64_t kIdLimit = std::int64_t{1} << 31;
  const bool in_range =
      id.is_number_unsigned() ? id.get<std::uint64_t>() < kIdLimit : id.get<std::int64_t>() >= 0;
  if (!in_range) fail(source, where + ": id", "id " + id.dump() + " is out of range [0, 2^31)");
  return static_cast<int>(id.get<std::int64_t>());
}

RobotSpec read_robot(const json& robot, std::size_t index, const std::string& source,
                     std::unordered_map<int, std::size_t>& index_of_id) {
  if (!robot.is_object()) {
    fail(source, "robot at index " + std::to_string(index),
         "expected an object, got " + type_text(robot));
  }
  RobotSpec spec;
  spec.id = read_id(robot, index, source);
  const std::string where = "robot " + std::to_string(spec.id);
  if (const auto [it, inserted] = index_of_id.emplace(spec.id, index); !inserted) {
    fail(source, where + " (index " + std::to_string(index) + ")",
         "duplicate id, also used by the robot at index " + std::to_string(it->second));
  }
  reject_unknown_keys(robot, kRobotKeys, source, where);
  spec.start = read_point(require(robot, "start", source, where), source, where + ": start");
  spec.goal = read_point(require(robot, "goal", source, where), source, where + ": goal");
  if (const auto it = robot.find("heading_deg"); it != robot.end()) {
    spec.heading_deg = read_number(*it, source, where + ": heading_deg");
  }
  if (const auto it = robot.find("speed"); it != robot.end()) {
    spec.speed = read_number(*it, source, where + ": speed");
  }
  return spec;
}

Scene parse_scene_named(const std::string& text, const std::string& source,
                        const std::string& default_name) {
  const json doc = parse_json(text, source);
  if (!doc.is_object()) fail(source, "top level", "expected a JSON object, got " + type_text(doc));
  reject_unknown_keys(doc, kTopKeys, source, "top level");

  Scene scene;
  scene.name = default_name;
  if (const auto it = doc.find("name"); it != doc.end()) {
    if (!it->is_string()) fail(source, "name", "expected a string, got " + type_text(*it));
    scene.name = it->get<std::string>();
    if (scene.name.empty() || scene.name.size() > kMaxNameBytes) {
      fail(source, "name", "must be 1 to " + std::to_string(kMaxNameBytes) + " bytes long");
    }
  }

  const json& arena = require(doc, "arena", source, "top level");
  const Vec2 size = read_point(arena, source, "arena");
  for (int axis = 0; axis < 2; ++axis) {
    if (!(size[axis] > 0.0 && size[axis] <= kMaxArenaSideM)) {
      fail(source, std::string("arena[") + std::to_string(axis) + "]",
           std::string(axis == 0 ? "width " : "height ") + number_text(size[axis]) +
               " m is out of range (0, 1e6]");
    }
  }
  scene.arena_w = size.x();
  scene.arena_h = size.y();

  if (const auto it = doc.find("params"); it != doc.end()) {
    if (!it->is_object()) fail(source, "params", "expected an object, got " + type_text(*it));
    // Names, types and ranges do not depend on the preset; relations between parameters do and
    // are checked by resolve_params.
    Params probe = preset_params(Preset::safe);
    for (const auto& [key, value] : it->items()) {
      const std::string problem = apply_param(probe, key, value);
      if (!problem.empty()) fail(source, "params." + key, problem);
    }
    scene.params = *it;
  }

  const json& robots = require(doc, "robots", source, "top level");
  if (!robots.is_array()) fail(source, "robots", "expected an array, got " + type_text(robots));
  if (robots.empty()) fail(source, "robots", "empty: a scene needs at least one robot");
  if (robots.size() > kMaxRobots) {
    fail(source, "robots",
         std::to_string(robots.size()) + " robots, more than the limit of " +
             std::to_string(kMaxRobots));
  }
  scene.robots.reserve(robots.size());
  std::unordered_map<int, std::size_t> index_of_id;
  index_of_id.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    scene.robots.push_back(read_robot(robots[i], i, source, index_of_id));
  }
  return scene;
}

json robot_to_json(const RobotSpec& r) {
  return json{{"id", r.id},
              {"start", {r.start.x(), r.start.y()}},
              {"goal", {r.goal.x(), r.goal.y()}},
              {"heading_deg", r.heading_deg},
              {"speed", r.speed}};
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source) {
  return parse_scene_named(text, source, "unnamed");
}

Params resolve_params(const Scene& scene, Preset preset, const std::string& source) {
  Params params = preset_params(preset);
  if (!scene.params.is_null()) {
    if (!scene.params.is_object()) {
      fail(source, "params", "expected an object, got " + type_text(scene.params));
    }
    for (const auto& [key, value] : scene.params.items()) {
      const std::string problem = apply_param(params, key, value);
      if (!problem.empty()) fail(source, "params." + key, problem);
    }
  }
  const std::string problem = check_params(params);
  if (!problem.empty()) {
    fail(source, "params", problem + " (preset " + std::string(preset_name(preset)) + ")");
  }
  return params;
}

Scene load_scene(const std::string& path, Preset preset) {
  const std::string text = read_text_file(path, kMaxSceneFileBytes);
  const Scene scene = parse_scene_named(text, path, std::filesystem::path(path).stem().string());
  const Params params = resolve_params(scene, preset, path);
  validate_scene(scene, params, path);
  return scene;
}

nlohmann::json scene_to_json(const Scene& scene) {
  json out = json::object();
  out["name"] = scene.name;
  out["arena"] = {scene.arena_w, scene.arena_h};
  if (!scene.params.is_null() && !scene.params.empty()) out["params"] = scene.params;
  json robots = json::array();
  for (const RobotSpec& r : scene.robots) robots.push_back(robot_to_json(r));
  out["robots"] = std::move(robots);
  return out;
}

std::string format_scene(const Scene& scene) {
  std::string out = "{\n";
  out += "  \"name\": " + json(scene.name).dump() + ",\n";
  out += "  \"arena\": [" + number_text(scene.arena_w) + ", " + number_text(scene.arena_h) + "],\n";
  if (!scene.params.is_null() && !scene.params.empty()) {
    out += "  \"params\": " + scene.params.dump() + ",\n";
  }
  out += "  \"robots\": [\n";
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    // Fixed key order (id, start, goal, heading, speed) reads better than nlohmann's sorted keys.
    out += "    {\"id\": " + std::to_string(r.id) + ", \"start\": [" + number_text(r.start.x()) +
           ", " + number_text(r.start.y()) + "], \"goal\": [" + number_text(r.goal.x()) + ", " +
           number_text(r.goal.y()) + "], \"heading_deg\": " + number_text(r.heading_deg) +
           ", \"speed\": " + number_text(r.speed) + "}";
    out += i + 1 < scene.robots.size() ? ",\n" : "\n";
  }
  out += "  ]\n}\n";
  return out;
}

}  // namespace multinav
