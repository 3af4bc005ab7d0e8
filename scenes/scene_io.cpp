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
#include "scenes/foundation/json_input.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

/// Deeper documents are rejected: a scene needs 4 levels, and nlohmann's DOM is recursive in
/// places (dump, comparison), so a hostile 100000-deep file must stop before a DOM is built.
constexpr int kMaxJsonDepth = 64;
/// A robot is at most 15 JSON values (10 without its model's fields); the rest of a valid scene is
/// well under 1000. Counting values in the first pass bounds the DOM's memory: a 64 MB file of
/// "[{},{},...]" would otherwise become a 10^7-element DOM (over 1 GB) before the robot count could
/// be checked.
constexpr std::size_t kMaxJsonValues = 15 * kMaxRobots + 1000;

constexpr std::array<std::string_view, 4> kTopKeys{"name", "arena", "params", "robots"};
/// A robot's keys: its own, then its model's (kRobotModelFields).
constexpr std::array<std::string_view, 10> kRobotKeys{
    "id", "start", "goal", "heading_deg", "speed", "radius_m", "v_max", "a_min", "a_max", "b_max"};
constexpr std::size_t kMaxNameBytes = 256;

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
      throw SceneError(source_, "", "duplicate key \"" + *dup + "\" in a JSON object");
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
    throw SceneError(source_, "",
                     "invalid JSON at byte " + std::to_string(position) + ": " + error.what());
  }

 private:
  void enter() {
    if (++depth_ > kMaxJsonDepth) {
      throw SceneError(source_, "",
                       "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
  }

  static constexpr std::size_t kNotArray = SIZE_MAX;
  /// Flag bit in arrays_ marking the robots array; the low bits count its elements.
  static constexpr std::size_t kRobotsArray = std::size_t{1} << 62;

  bool value() {
    if (++values_ > kMaxJsonValues) {
      throw SceneError(source_, "",
                       "more than " + std::to_string(kMaxJsonValues) +
                           " JSON values (a scene of the largest size, " +
                           std::to_string(kMaxRobots) + " robots, has fewer)");
    }
    if (!arrays_.empty() && arrays_.back() != kNotArray) {
      const std::size_t n = ++arrays_.back() & ~kRobotsArray;
      if ((arrays_.back() & kRobotsArray) != 0 && n > kMaxRobots) {
        // Counting stops here: the message gives the count so far, like parse_scene's.
        throw SceneError(
            source_, "robots",
            std::to_string(n) + "+ robots, more than the limit of " + std::to_string(kMaxRobots));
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

json parse_json(const std::string& text, const JsonReader& in) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so "{...}\0GARBAGE" would parse.
  in.reject_nul(text);
  StructureCheck check(in.source());
  json::sax_parse(text, &check, json::input_format_t::json, /*strict=*/true,
                  /*ignore_comments=*/false);
  try {
    return json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::exception& e) {  // not expected after the first pass
    in.fail("", std::string("invalid JSON: ") + e.what());
  }
}

Vec2 read_point(const json& value, const JsonReader& in, const std::string& where) {
  if (!value.is_array() || value.size() != 2) {
    const std::string got = value.is_array()
                                ? "an array of " + std::to_string(value.size()) + " elements"
                                : json_type_name(value);
    in.fail(where, "expected an array [x, y] of 2 numbers, got " + got);
  }
  return Vec2(in.number(value[0], where + "[0]"), in.number(value[1], where + "[1]"));
}

/// The robot's id, or an error naming the robot by its index.
int read_id(const json& robot, std::size_t index, const JsonReader& in) {
  const std::string field = "robot at index " + std::to_string(index) + ": id";
  return static_cast<int>(in.integer_in(in.required(robot, "id", field), field, 0,
                                        (std::int64_t{1} << 31) - 1, "[0, 2^31)"));
}

RobotSpec read_robot(const json& robot, std::size_t index, const JsonReader& in,
                     std::unordered_map<int, std::size_t>& index_of_id) {
  in.object(robot, "robot at index " + std::to_string(index));
  RobotSpec spec;
  spec.id = read_id(robot, index, in);
  const std::string where = "robot " + std::to_string(spec.id);
  if (const auto [it, inserted] = index_of_id.emplace(spec.id, index); !inserted) {
    in.fail(where + " (index " + std::to_string(index) + ")",
            "duplicate id, also used by the robot at index " + std::to_string(it->second));
  }
  in.only_keys(robot, kRobotKeys, where);
  spec.start = read_point(in.required(robot, "start", where + ": start"), in, where + ": start");
  spec.goal = read_point(in.required(robot, "goal", where + ": goal"), in, where + ": goal");
  if (const json* heading = in.optional(robot, "heading_deg")) {
    spec.heading_deg = in.number(*heading, where + ": heading_deg");
  }
  if (const json* speed = in.optional(robot, "speed")) {
    spec.speed = in.number(*speed, where + ": speed");
  }
  // Limits depend on the parameters in force (a_min <= a_max): robot_models checks them.
  for (const RobotModelField& f : kRobotModelFields) {
    if (const json* value = in.optional(robot, f.name)) {
      spec.model.*f.override = in.number(*value, where + ": " + std::string(f.name));
    }
  }
  return spec;
}

/// Applies the overrides in `overrides` (a scene's "params") to `params`.
void apply_params(Params& params, const json& overrides, const JsonReader& in) {
  for (const auto& [key, value] : in.object(overrides, "params").items()) {
    const std::string problem = apply_param(params, key, value);
    if (!problem.empty()) in.fail("params." + key, problem);
  }
}

Scene parse_scene_named(const std::string& text, const std::string& source,
                        const std::string& default_name) {
  const JsonReader in(source);
  const json doc = parse_json(text, in);
  in.object(doc, "top level");
  in.only_keys(doc, kTopKeys, "top level");

  Scene scene;
  scene.name = default_name;
  if (const json* name = in.optional(doc, "name")) {
    scene.name = in.string(*name, "name");
    if (scene.name.empty() || scene.name.size() > kMaxNameBytes) {
      in.fail("name", "must be 1 to " + std::to_string(kMaxNameBytes) + " bytes long");
    }
  }

  const Vec2 size = read_point(in.required(doc, "arena", "arena"), in, "arena");
  for (int axis = 0; axis < 2; ++axis) {
    if (!(size[axis] > 0.0 && size[axis] <= kMaxArenaSideM)) {
      in.fail(std::string("arena[") + std::to_string(axis) + "]",
              out_of_range_problem(
                  std::string(axis == 0 ? "width " : "height ") + number_text(size[axis]) + " m",
                  arena_side_allowed()));
    }
  }
  scene.arena_w = size.x();
  scene.arena_h = size.y();

  if (const json* params = in.optional(doc, "params")) {
    // Names, types and ranges do not depend on the preset; relations between parameters do and
    // are checked by resolve_params.
    Params probe = preset_params(Preset::safe);
    apply_params(probe, *params, in);
    scene.params = *params;
  }

  const json& robots = in.array(in.required(doc, "robots", "robots"), "robots");
  if (robots.empty()) in.fail("robots", "empty: a scene needs at least one robot");
  if (robots.size() > kMaxRobots) {
    in.fail("robots", std::to_string(robots.size()) + " robots, more than the limit of " +
                          std::to_string(kMaxRobots));
  }
  scene.robots.reserve(robots.size());
  std::unordered_map<int, std::size_t> index_of_id;
  index_of_id.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    scene.robots.push_back(read_robot(robots[i], i, in, index_of_id));
  }
  return scene;
}

json robot_to_json(const RobotSpec& r) {
  json out{{"id", r.id},
           {"start", {r.start.x(), r.start.y()}},
           {"goal", {r.goal.x(), r.goal.y()}},
           {"heading_deg", r.heading_deg},
           {"speed", r.speed}};
  for (const RobotModelField& f : kRobotModelFields) {
    if (const std::optional<double>& value = r.model.*f.override) out[std::string(f.name)] = *value;
  }
  return out;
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
  const JsonReader in(source);
  Params params = defaults;
  if (!scene.params.is_null()) apply_params(params, scene.params, in);
  const std::string problem = check_params(params);
  if (!problem.empty()) in.fail("params", problem + " (" + defaults_name + ")");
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
    // Fixed key order (id, start, goal, heading, speed, then the model's fields) reads better than
    // nlohmann's sorted keys.
    out += "    {\"id\": " + std::to_string(r.id) + ", \"start\": [" + number_text(r.start.x()) +
           ", " + number_text(r.start.y()) + "], \"goal\": [" + number_text(r.goal.x()) + ", " +
           number_text(r.goal.y()) + "], \"heading_deg\": " + number_text(r.heading_deg) +
           ", \"speed\": " + number_text(r.speed);
    for (const RobotModelField& f : kRobotModelFields) {
      if (const std::optional<double>& value = r.model.*f.override) {
        out += ", \"" + std::string(f.name) + "\": " + number_text(*value);
      }
    }
    out += "}";
    out += i + 1 < scene.robots.size() ? ",\n" : "\n";
  }
  out += "  ]\n}\n";
  return out;
}

}  // namespace multinav
