// Scene files: parsing (syntax, keys, types, finiteness), parameter resolution and writing.
// Geometry is checked in scene_validate.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <unordered_map>

#include "scenes/foundation/file_io.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

/// Deeper documents are rejected: a scene needs 4 levels, and nlohmann's DOM is recursive in
/// places (dump, comparison), so a hostile 100000-deep file must stop before a DOM is built.
constexpr int kMaxJsonDepth = 64;
/// A robot is 10 JSON values; the rest of a valid scene is well under 1000. Counting values in the
/// first pass bounds the DOM's memory: a 64 MB file of "[{},{},...]" would otherwise become a
/// 10^7-element DOM (over 1 GB) before the robot count could be checked.
constexpr std::size_t kMaxJsonValues = 10 * kMaxRobots + 1000;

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

/// First pass over the text, without building anything: syntax, nesting depth and repeated keys.
/// nlohmann's SAX parser is iterative, so a hostile 100000-deep file costs nothing here; and a
/// repeated key, which nlohmann's DOM would resolve silently to the last value, is an error.
/// (nlohmann's callback parser could do the same in one pass, but it is about 40 times slower.)
class StructureCheck final : public json::json_sax_t {
 public:
  explicit StructureCheck(const std::string& source) : source_(source) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }

  bool start_object(std::size_t) override {
    value();
    arrays_.push_back(kNotArray);
    enter();
    // One key list per open object, reused across objects at the same depth.
    if (keys_.size() < static_cast<std::size_t>(depth_)) keys_.resize(depth_);
    keys_[depth_ - 1].clear();
    return true;
  }
  bool key(string_t& key) override {
    keys_[depth_ - 1].push_back(key);
    return true;
  }
  bool end_object() override {
    std::vector<std::string>& keys = keys_[depth_ - 1];
    std::sort(keys.begin(), keys.end());
    if (const auto dup = std::adjacent_find(keys.begin(), keys.end()); dup != keys.end()) {
      throw SceneError(source_ + ": duplicate key \"" + *dup + "\" in a JSON object");
    }
    --depth_;
    arrays_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    value();
    // The top-level "robots" array is counted against kMaxRobots, with parse_scene's message.
    const bool robots = depth_ == 1 && arrays_.back() == kNotArray && !keys_[0].empty() &&
                        keys_[0].back() == "robots";
    arrays_.push_back(robots ? kRobotsArray : 0);
    enter();
    return true;
  }
  bool end_array() override {
    --depth_;
    arrays_.pop_back();
    return true;
  }

  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& error) override {
    // Also reached for literals beyond the double range (1e999), which nlohmann rejects.
    throw SceneError(source_ + ": invalid JSON at byte " + std::to_string(position) + ": " +
                     error.what());
  }

 private:
  void enter() {
    if (++depth_ > kMaxJsonDepth) {
      throw SceneError(source_ + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                       " levels");
    }
  }

  static constexpr std::size_t kNotArray = SIZE_MAX;
  /// Flag bit in arrays_ marking the robots array; the low bits count its elements.
  static constexpr std::size_t kRobotsArray = std::size_t{1} << 62;

  bool value() {
    if (++values_ > kMaxJsonValues) {
      throw SceneError(source_ + ": more than " + std::to_string(kMaxJsonValues) +
                       " JSON values (a scene of the largest size, " + std::to_string(kMaxRobots) +
                       " robots, has fewer)");
    }
    if (!arrays_.empty() && arrays_.back() != kNotArray) {
      const std::size_t n = ++arrays_.back() & ~kRobotsArray;
      if ((arrays_.back() & kRobotsArray) != 0 && n > kMaxRobots) {
        // Counting stops here: the message gives the count so far, like parse_scene's.
        throw SceneError(source_ + ": robots: " + std::to_string(n) +
                         "+ robots, more than the limit of " + std::to_string(kMaxRobots));
      }
    }
    return true;
  }

  const std::string& source_;
  int depth_ = 0;
  std::size_t values_ = 0;
  /// Per open container: kNotArray for an object, else the array's element count (and flag).
  std::vector<std::size_t> arrays_;
  std::vector<std::vector<std::string>> keys_;
};

json parse_json(const std::string& text, const std::string& source) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{...}\0GARBAGE" would parse;
  // JSON text never contains one (control characters in strings must be escaped).
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    throw SceneError(source + ": invalid JSON: NUL byte at offset " + std::to_string(nul));
  }
  StructureCheck check(source);
  json::sax_parse(text, &check, json::input_format_t::json, /*strict=*/true,
                  /*ignore_comments=*/false);
  try {
    return json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::exception& e) {  // not expected after the first pass
    throw SceneError(source + ": invalid JSON: " + e.what());
  }
}

double read_number(const json& value, const std::string& source, const std::string& where) {
  if (!value.is_number()) fail(source, where, "expected a number, got " + type_text(value));
  const double v = value.get<double>();
  // JSON has no NaN or infinity, and parse_json rejects overflowing literals; this is a second
  // line of defence should the parser ever map them to infinity.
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
  return resolve_params(scene, preset_params(preset), "preset " + std::string(preset_name(preset)),
                        source);
}

Params resolve_params(const Scene& scene, const Params& defaults, const std::string& defaults_name,
                      const std::string& source) {
  Params params = defaults;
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
    fail(source, "params", problem + " (" + defaults_name + ")");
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
