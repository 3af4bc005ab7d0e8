// parse_scene: syntax, keys, types and finiteness; scene_to_json / format_scene round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "scene_test_util.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

constexpr const char* kSource = "bad-scene.json";

json good_scene() {
  return json::parse(R"({
    "name": "crossing",
    "arena": [19.95, 19.95],
    "params": {"dt_s": 2, "d_min_m": 3.2, "a_min": 0.005, "a_max": 0.05, "v_max": 0.3,
               "radius_m": 0.5},
    "robots": [
      {"id": 1, "start": [2.0, 3.0], "goal": [15.0, 17.0], "heading_deg": 30, "speed": 0.0},
      {"id": 7, "start": [10, 10], "goal": [4.5, 12.25]}
    ]
  })");
}

/// The good scene with one change applied, as text.
std::string with(const std::function<void(json&)>& change) {
  json doc = good_scene();
  change(doc);
  return doc.dump();
}

Scene parse(const std::string& text) {
  return parse_scene(text, kSource);
}

TEST(ParseScene, GoodScene) {
  const Scene s = parse(good_scene().dump());
  EXPECT_EQ(s.name, "crossing");
  EXPECT_EQ(s.arena_w, 19.95);
  EXPECT_EQ(s.arena_h, 19.95);
  EXPECT_EQ(s.params.size(), 6u);
  EXPECT_EQ(s.params.at("d_min_m"), 3.2);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].id, 1);
  EXPECT_EQ(s.robots[0].start, Vec2(2.0, 3.0));
  EXPECT_EQ(s.robots[0].goal, Vec2(15.0, 17.0));
  EXPECT_EQ(s.robots[0].heading_deg, 30.0);
  EXPECT_EQ(s.robots[0].speed, 0.0);
  EXPECT_EQ(s.robots[1].id, 7);
  EXPECT_EQ(s.robots[1].start, Vec2(10.0, 10.0));
  EXPECT_EQ(s.robots[1].goal, Vec2(4.5, 12.25));
}

TEST(ParseScene, OptionalKeysHaveDefaults) {
  const Scene s = parse(with([](json& d) {
    d.erase("name");
    d.erase("params");
    d["robots"][0].erase("heading_deg");
    d["robots"][0].erase("speed");
  }));
  EXPECT_EQ(s.name, "unnamed");
  EXPECT_TRUE(s.params.is_object());
  EXPECT_TRUE(s.params.empty());
  EXPECT_EQ(s.robots[0].heading_deg, 0.0);
  EXPECT_EQ(s.robots[0].speed, 0.0);
}

TEST(ParseScene, RejectsInvalidJsonWithBytePosition) {
  const std::string message = test::expect_scene_error(
      [] { parse(R"({"arena": [1, 2], "robots": [})"); }, {kSource, "invalid JSON", "byte 30"});
  EXPECT_FALSE(message.empty());
  EXPECT_SCENE_ERROR(parse(""), kSource, "invalid JSON");
  EXPECT_SCENE_ERROR(parse("{\"arena\": [1, 2]} trailing"), kSource, "invalid JSON");
  EXPECT_SCENE_ERROR(parse("{\"arena\": [NaN, 2]}"), kSource, "invalid JSON");
}

TEST(ParseScene, RejectsDeepNestingWithoutOverflowingTheStack) {
  const std::string deep_arrays = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_SCENE_ERROR(parse(deep_arrays), kSource, "nested deeper than 64");
  std::string deep_objects;
  for (int i = 0; i < 100000; ++i) deep_objects += "{\"a\":";
  deep_objects += "1" + std::string(100000, '}');
  EXPECT_SCENE_ERROR(parse(deep_objects), kSource, "nested deeper than 64");
  // Unterminated, so the parser never sees the end: still a clean error.
  EXPECT_SCENE_ERROR(parse(std::string(1000000, '[')), kSource, "nested");
}

TEST(ParseScene, SixtyFourLevelsAreNotANestingError) {
  // The top-level object is level 1; a value 63 arrays deep under it makes 64 levels.
  const std::string at_limit = "{\"extra\": " + std::string(63, '[') + std::string(63, ']') + "}";
  const std::string message =
      test::expect_scene_error([&] { parse(at_limit); }, {kSource, "unknown key"});
  EXPECT_EQ(message.find("nested"), std::string::npos) << message;
  const std::string over = "{\"extra\": " + std::string(64, '[') + std::string(64, ']') + "}";
  EXPECT_SCENE_ERROR(parse(over), kSource, "nested");
}

TEST(ParseScene, RejectsDuplicateKeys) {
  EXPECT_SCENE_ERROR(parse(R"({"arena": [5, 5], "arena": [6, 6], "robots": []})"), kSource,
                     "duplicate key \"arena\"");
  EXPECT_SCENE_ERROR(
      parse(R"({"arena": [5, 5], "robots": [{"id": 1, "start": [1, 1], "start": [2, 2]}]})"),
      kSource, "duplicate key \"start\"");
}

TEST(ParseScene, RejectsNonObjectTopLevel) {
  EXPECT_SCENE_ERROR(parse("[1, 2]"), kSource, "top level", "object");
  EXPECT_SCENE_ERROR(parse("42"), kSource, "top level", "object");
}

TEST(ParseScene, RejectsUnknownTopLevelKey) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["colour"] = "red"; })), kSource,
                     "unknown key \"colour\"", "top level");
}

TEST(ParseScene, RejectsMissingArena) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d.erase("arena"); })), kSource, "missing", "arena");
}

TEST(ParseScene, RejectsMissingRobots) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d.erase("robots"); })), kSource, "missing", "robots");
}

TEST(ParseScene, RejectsBadName) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["name"] = 5; })), kSource, "name", "string");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["name"] = ""; })), kSource, "name", "long");
}

TEST(ParseScene, RejectsArenaOfWrongType) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["arena"] = "big"; })), kSource, "arena", "array");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["arena"] = {10, 10, 10};
                     })),
                     kSource, "arena", "3 elements");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["arena"] = {10, "10"};
                     })),
                     kSource, "arena[1]", "number");
}

TEST(ParseScene, RejectsNumbersBeyondTheDoubleRange) {
  // JSON has no infinity or NaN (see RejectsInvalidJsonWithBytePosition); an overflowing literal
  // is the only way to write one, and it is rejected while parsing.
  const std::string arena = R"({"arena": [1e999, 10], "robots": [{"id": 1, "start": [1, 1],
                                "goal": [1, 1]}]})";
  EXPECT_SCENE_ERROR(parse(arena), kSource, "invalid JSON", "1e999");
  const std::string start = R"({"arena": [10, 10], "robots": [{"id": 4, "start": [-1e999, 1],
                                "goal": [1, 1]}]})";
  EXPECT_SCENE_ERROR(parse(start), kSource, "invalid JSON", "-1e999");
  // Tiny numbers underflow to zero, which is finite and fine.
  const Scene s = parse(R"({"arena": [10, 10], "robots": [{"id": 4, "start": [5, 5],
                            "goal": [5, 5], "heading_deg": 1e-400}]})");
  EXPECT_EQ(s.robots[0].heading_deg, 0.0);
}

TEST(ParseScene, RejectsArenaOutOfRange) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["arena"] = {0, 10};
                     })),
                     kSource, "arena[0]", "range");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["arena"] = {10, -3};
                     })),
                     kSource, "arena[1]", "range");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["arena"] = {10, 1.5e6};
                     })),
                     kSource, "arena[1]", "range");
  EXPECT_NO_THROW(parse(with([](json& d) { d["arena"] = {1e6, 1e6}; })));
}

TEST(ParseScene, RejectsBadParams) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["params"] = {1, 2};
                     })),
                     kSource, "params", "object");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["params"]["dt"] = 2; })), kSource, "params.dt",
                     "unknown");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["params"]["dt_s"] = "2"; })), kSource,
                     "params.dt_s", "number");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["params"]["rounds"] = 1.5; })), kSource,
                     "params.rounds", "integer");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["params"]["dt_s"] = 500; })), kSource,
                     "params.dt_s", "range");
}

TEST(ParseScene, RejectsRobotsOfWrongType) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"] = json::object(); })), kSource, "robots",
                     "array");
}

TEST(ParseScene, RejectsZeroRobots) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"] = json::array(); })), kSource, "robots",
                     "empty");
}

TEST(ParseScene, RejectsMoreThanMaxRobots) {
  // The count is checked before the elements, so placeholders suffice.
  std::string text = R"({"arena": [10, 10], "robots": [0)";
  for (std::size_t i = 1; i <= kMaxRobots; ++i) text += ",0";
  text += "]}";
  EXPECT_SCENE_ERROR(parse(text), kSource, "robots", "200001", "limit");
}

TEST(ParseScene, RejectsRobotThatIsNotAnObject) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1] = 7; })), kSource, "robot at index 1",
                     "object");
}

TEST(ParseScene, RejectsMissingId) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1].erase("id"); })), kSource,
                     "robot at index 1", "missing", "id");
}

TEST(ParseScene, RejectsIdsThatAreNotIntegers) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = 1.5; })), kSource,
                     "robot at index 1", "id", "integer");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = 2.0; })), kSource,
                     "robot at index 1", "integer");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = "7"; })), kSource,
                     "robot at index 1", "integer");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = true; })), kSource,
                     "robot at index 1", "integer");
}

TEST(ParseScene, RejectsIdsOutOfRange) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = -1; })), kSource,
                     "robot at index 1", "range");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = 2147483648LL; })), kSource,
                     "robot at index 1", "range");
  EXPECT_SCENE_ERROR(parse(R"({"arena": [10, 10], "robots": [{"id": 100000000000000000000}]})"),
                     kSource, "robot at index 0", "integer");
  const Scene s = parse(with([](json& d) { d["robots"][1]["id"] = 2147483647; }));
  EXPECT_EQ(s.robots[1].id, 2147483647);
  EXPECT_EQ(parse(with([](json& d) { d["robots"][1]["id"] = 0; })).robots[1].id, 0);
}

TEST(ParseScene, RejectsDuplicateIds) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["id"] = 1; })), kSource, "robot 1",
                     "index 1", "duplicate", "index 0");
}

TEST(ParseScene, RejectsUnknownRobotKey) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["robots"][1]["gaol"] = {1, 1};
                     })),
                     kSource, "robot 7", "unknown key \"gaol\"");
}

TEST(ParseScene, RejectsMissingStartOrGoal) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1].erase("start"); })), kSource,
                     "robot 7", "missing", "start");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1].erase("goal"); })), kSource, "robot 7",
                     "missing", "goal");
}

TEST(ParseScene, RejectsPointsOfWrongType) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["start"] = "here"; })), kSource,
                     "robot 7", "start", "array");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["goal"] = {1}; })), kSource, "robot 7",
                     "goal", "1 elements");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["robots"][1]["goal"] = {1, nullptr};
                     })),
                     kSource, "robot 7", "goal[1]", "number");
  EXPECT_SCENE_ERROR(parse(with([](json& d) {
                       d["robots"][1]["start"] = {{"x", 1}, {"y", 2}};
                     })),
                     kSource, "robot 7", "start", "array");
}

TEST(ParseScene, RejectsHeadingAndSpeedOfWrongType) {
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["heading_deg"] = "north"; })), kSource,
                     "robot 7", "heading_deg", "number");
  EXPECT_SCENE_ERROR(parse(with([](json& d) { d["robots"][1]["speed"] = false; })), kSource,
                     "robot 7", "speed", "number");
}

Scene awkward_scene() {
  Scene s;
  s.name = "round \"trip\" \xc3\xa9";
  s.arena_w = 0.1 + 0.2;  // 0.30000000000000004
  s.arena_h = 1e6;
  s.params = {{"dt_s", 0.7}, {"partial_coordination", "tangent"}, {"rounds", 2}};
  for (int i = 0; i < 5; ++i) {
    RobotSpec r;
    r.id = 1000 * i + 3;
    r.start = Vec2(1.0 / 3.0 + i, 2.0 / 7.0);
    r.goal = Vec2(std::nextafter(5.0, 6.0), 1e-7 * (i + 1));
    r.heading_deg = -179.99999999999997 + i;
    r.speed = 0.1 * i;
    s.robots.push_back(r);
  }
  return s;
}

TEST(SceneToJson, RoundTripsExactly) {
  const Scene original = awkward_scene();
  const Scene again = parse(scene_to_json(original).dump());
  test::expect_same_scene(again, original);
}

TEST(FormatScene, RoundTripsExactlyAndPutsOneRobotPerLine) {
  const Scene original = awkward_scene();
  const std::string text = format_scene(original);
  test::expect_same_scene(parse(text), original);
  EXPECT_EQ(json::parse(text), scene_to_json(original));
  EXPECT_EQ(text.rfind("{\n  \"name\": ", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5 + 5 + 2) << text;
}

TEST(SceneToJson, OmitsEmptyParams) {
  Scene s = awkward_scene();
  s.params = json::object();
  EXPECT_FALSE(scene_to_json(s).contains("params"));
  EXPECT_EQ(format_scene(s).find("params"), std::string::npos);
  test::expect_same_scene(parse(format_scene(s)), s);
}

}  // namespace
}  // namespace multinav
