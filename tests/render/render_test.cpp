// Tests of the render library on small synthetic reports: report validation, pixel placement and
// colours, orientation, grid, text, PNG round trip, determinism, output safety, training CSVs.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <nlohmann/json.hpp>

#include "render/display_list.hpp"
#include "render/drawings.hpp"
#include "render/dynlib.hpp"
#include "render/font.hpp"
#include "render/rasterizer.hpp"
#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"

namespace multinav::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A small valid report: a 10 x 10 m arena, robots moving in straight lines at constant speed.
json robot_json(int id, Vec2 a, Vec2 b, double duration, double heading_deg) {
  json path = json::array();
  for (double t = 0; t <= duration + 1e-9; t += 0.5) {
    const Vec2 p = a + (b - a) * (t / duration);
    path.push_back({t, p.x(), p.y(), heading_deg});
  }
  return {{"id", id},
          {"start", {a.x(), a.y()}},
          {"goal", {b.x(), b.y()}},
          {"reached", true},
          {"travel_time_s", duration},
          {"straight_line_time_s", duration},
          {"intervals", 5},
          {"t_rem_s", 0.0},
          {"violations", 0},
          {"path", path}};
}

json base_report() {
  json r = {{"format", "multinav-report/1"},
            {"scene", "test"},
            {"arena", {10.0, 10.0}},
            {"planner", "pfm"},
            {"strategy", 2},
            {"preset", "safe"},
            {"params", {{"dt_s", 2.0}, {"d_min_m", 3.2}, {"radius_m", 1.0}}},
            {"collision_free", true},
            {"all_reached", true},
            {"total_travel_time_s", 20.0},
            {"min_clearance_m", 2.5},
            {"end_time_s", 10.0},
            {"planning_cpu_s", nullptr},
            {"physics_cpu_s", nullptr},
            {"robots", json::array()},
            {"contacts", json::array()},
            {"decisions", json::array()}};
  r["robots"].push_back(robot_json(1, {2, 2}, {8, 8}, 10, 45));
  r["robots"].push_back(robot_json(2, {8, 2}, {2, 8}, 10, 135));
  r["decisions"].push_back({{"interval", 0},
                            {"round", 0},
                            {"robot", 1},
                            {"critical", 2},
                            {"distance_m", 6},
                            {"angle_deg", 0},
                            {"deviation_deg", 0},
                            {"accel", 0.01},
                            {"role", "zero"}});
  r["decisions"].push_back({{"interval", 0},
                            {"round", 0},
                            {"robot", 2},
                            {"critical", 1},
                            {"distance_m", 6},
                            {"angle_deg", 0},
                            {"deviation_deg", 0},
                            {"accel", 0.01},
                            {"role", "partial"}});
  return r;
}

/// A report with one robot standing still at `pos` (heading 0) for 4 s.
json still_robot(Vec2 pos) {
  json r = base_report();
  r["robots"] = json::array({robot_json(1, pos, pos, 4, 0)});
  r["decisions"] = json::array();
  r["end_time_s"] = 4.0;
  return r;
}

std::string expect_report_error(const json& j) {
  try {
    parse_report(j, "bad.json");
  } catch (const ReportError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ReportError";
  return {};
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("multinav_render_test_" + std::to_string(::getpid()) + "_" + std::to_string(count_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
  static inline int count_ = 0;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Calls f(command, the groups open around it, innermost last) for every command of `dl` that
/// is not a group's start or end.
template <typename F>
void visit_in_groups(const DisplayList& dl, F f) {
  std::vector<std::string> groups;
  for (const Command& c : dl.commands) {
    if (const auto* g = std::get_if<GroupCmd>(&c)) {
      if (g->id.empty()) {
        groups.pop_back();
      } else {
        groups.push_back(g->id);
      }
      continue;
    }
    f(c, groups);
  }
}

bool is_red(Rgba c) {
  return c.r > 170 && c.g < 70 && c.b < 70;
}
bool is_background(Rgba c) {
  return c.r == 255 && c.g == 255 && c.b == 255;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    font_ = new Font();
    raster_ = new Rasterizer();
  }
  static void TearDownTestSuite() {
    delete raster_;
    delete font_;
  }
  static Font* font_;
  static Rasterizer* raster_;
};
Font* RenderTest::font_ = nullptr;
Rasterizer* RenderTest::raster_ = nullptr;

// ---------------------------------------------------------------------------------------------
// Report validation

TEST(ReportTest, ParsesAValidReport) {
  const ReportView v = parse_report(base_report(), "ok.json");
  EXPECT_EQ(v.robots.size(), 2u);
  EXPECT_EQ(v.robots[1].id, 2);
  EXPECT_DOUBLE_EQ(v.dt_s, 2.0);
  EXPECT_EQ(v.decisions[1].role, Role::partial);
  EXPECT_EQ(v.decisions[0].critical, 2);
  EXPECT_EQ(v.index_of(2), 1);
  EXPECT_EQ(v.index_of(7), -1);
}

TEST(ReportTest, NullEndTimeFallsBackToLastSample) {
  json j = base_report();
  j["end_time_s"] = nullptr;
  j["robots"][0]["travel_time_s"] = nullptr;
  const ReportView v = parse_report(j, "ok.json");
  EXPECT_DOUBLE_EQ(v.end_time_s, 10.0);
  EXPECT_FALSE(v.robots[0].travel_time_s.has_value());
}

TEST(ReportTest, RejectsBadReportsNamingTheField) {
  json j = base_report();
  j.erase("arena");
  EXPECT_NE(expect_report_error(j).find("bad.json: arena: missing"), std::string::npos);

  j = base_report();
  j["format"] = "something-else/2";
  EXPECT_NE(expect_report_error(j).find("format"), std::string::npos);

  j = base_report();
  j["params"]["dt_s"] = "two";
  const std::string type_msg = expect_report_error(j);
  EXPECT_NE(type_msg.find("params.dt_s"), std::string::npos) << type_msg;
  EXPECT_NE(type_msg.find("bad.json"), std::string::npos) << type_msg;

  j = base_report();
  j["robots"][1]["path"][3][1] = std::nan("");
  EXPECT_NE(expect_report_error(j).find("robots[1].path[3][1]: expected a finite number"),
            std::string::npos);

  j = base_report();
  j["contacts"].push_back({{"t", 1.0}, {"a", 1}, {"b", 9}, {"point", {1.0, 1.0}}});
  EXPECT_NE(expect_report_error(j).find("contacts[0].b: robot 9 is not in the report"),
            std::string::npos);

  j = base_report();
  j["decisions"][1]["critical"] = 42;
  EXPECT_NE(expect_report_error(j).find("decisions[1].critical: robot 42"), std::string::npos);

  j = base_report();
  j["decisions"][0]["role"] = "boss";
  EXPECT_NE(expect_report_error(j).find("decisions[0].role"), std::string::npos);

  j = base_report();
  std::swap(j["robots"][0]["path"][1], j["robots"][0]["path"][2]);
  EXPECT_NE(expect_report_error(j).find("robots[0].path[2][0]: sample times must increase"),
            std::string::npos);

  j = base_report();
  j["robots"][1]["id"] = 1;
  EXPECT_NE(expect_report_error(j).find("robots[1].id"), std::string::npos);

  EXPECT_NE(expect_report_error(json::array()).find("top level: expected an object, got an array"),
            std::string::npos);
}

/// base_report() with robot 1 not arrived and stuck behind robot 2 since 4 s.
json stuck_report() {
  json j = base_report();
  j["all_reached"] = false;
  j["robots"][0]["reached"] = false;
  j["stuck"] = json::array(
      {{{"id", 1}, {"position", {5.0, 5.0}}, {"since_s", 4.0}, {"behind", json::array({2})}}});
  return j;
}

TEST(ReportTest, ReadsTheStuckRobots) {
  EXPECT_TRUE(parse_report(base_report(), "ok.json").stuck.empty());
  const ReportView v = parse_report(stuck_report(), "stuck.json");
  ASSERT_EQ(v.stuck.size(), 1u);
  EXPECT_EQ(v.stuck[0].id, 1);
  EXPECT_EQ(v.stuck[0].position, Vec2(5.0, 5.0));
  EXPECT_DOUBLE_EQ(v.stuck[0].since_s, 4.0);
  EXPECT_EQ(v.stuck[0].behind, std::vector<int>{2});
}

TEST(ReportTest, RefusesBadStuckRobotsNamingTheField) {
  const auto refused = [](const std::function<void(json&)>& spoil, const std::string& expected) {
    json j = stuck_report();
    spoil(j);
    const std::string message = expect_report_error(j);
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  };
  refused([](json& j) { j["stuck"] = json::object(); }, "stuck: expected an array");
  refused([](json& j) { j["stuck"][0]["id"] = 9; }, "stuck[0].id: robot 9 is not in the report");
  refused([](json& j) { j["stuck"][0]["id"] = 2; }, "stuck[0].id: robot 2 reached its goal");
  refused([](json& j) { j["stuck"].push_back(j["stuck"][0]); }, "stuck[1].id: robot 1 is listed");
  refused([](json& j) { j["stuck"][0].erase("since_s"); }, "stuck[0].since_s: missing");
  refused([](json& j) { j["stuck"][0]["since_s"] = -1.0; }, "stuck[0].since_s");
  refused([](json& j) { j["stuck"][0]["since_s"] = 11.0; }, "end_time_s = 10");
  refused([](json& j) { j["stuck"][0]["position"] = {5.0}; }, "stuck[0].position: expected");
  refused([](json& j) { j["stuck"][0]["position"][1] = 1e300; }, "stuck[0].position[1]");
  refused([](json& j) { j["stuck"][0]["behind"] = 2; }, "stuck[0].behind: expected an array");
  refused([](json& j) { j["stuck"][0]["behind"] = {1}; }, "not behind itself");
  refused([](json& j) { j["stuck"][0]["behind"] = {7}; }, "stuck[0].behind[0]: robot 7");
  refused([](json& j) { j["stuck"][0]["behind"] = {2, 2}; }, "stuck[0].behind[1]: robot 2 is");
  refused([](json& j) { j["stuck"][0]["behind"] = {"2"}; }, "stuck[0].behind[0]");
}

TEST(ReportTest, LoadReportErrors) {
  TempDir dir;
  EXPECT_THROW(load_report(dir.file("missing.json")), FileError);
  std::ofstream(dir.file("broken.json")) << "{\"format\": ";
  try {
    load_report(dir.file("broken.json"));
    ADD_FAILURE();
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json: invalid JSON"), std::string::npos);
  }
  std::ofstream(dir.file("ok.json")) << base_report().dump();
  EXPECT_EQ(load_report(dir.file("ok.json")).robots.size(), 2u);
}

TEST(ReportTest, SampleAtInterpolatesAndHolds) {
  const ReportView v = parse_report(base_report(), "ok.json");
  const PathSampleView s = sample_at(v.robots[0], 2.25);
  EXPECT_NEAR(s.pos.x(), 2.0 + 6.0 * 0.225, 1e-9);
  EXPECT_NEAR(s.pos.y(), 2.0 + 6.0 * 0.225, 1e-9);
  const PathSampleView after = sample_at(v.robots[0], 100.0);
  EXPECT_DOUBLE_EQ(after.pos.x(), 8.0);
  const PathSampleView before = sample_at(v.robots[0], -1.0);
  EXPECT_DOUBLE_EQ(before.pos.x(), 2.0);
}

// ---------------------------------------------------------------------------------------------
// Pixels

TEST_F(RenderTest, RobotLandsOnItsPixelsInItsColour) {
  const ReportView v = parse_report(still_robot({3.0, 6.0}), "still.json");
  const int size = 256;
  const Image img = raster_->draw(build_frame(v, size, *font_, 1.0), *font_);
  const Viewport vp = frame_viewport(v, size);
  const Point c = vp.to_px({3.0, 6.0});
  const float r = vp.scale * 1.0f;
  ASSERT_GT(r, 12.0f);
  // Left of the centre (the heading line points right, +x), well inside the disk.
  const int x = static_cast<int>(c.x - r * 0.5f), y = static_cast<int>(c.y);
  EXPECT_EQ(img.at(x, y), robot_colour(0));
  EXPECT_EQ(img.at(static_cast<int>(c.x), static_cast<int>(c.y - r * 0.5f)), robot_colour(0));
  // The heading line (white) runs to the right of the centre.
  EXPECT_EQ(img.at(static_cast<int>(c.x + r * 0.5f), static_cast<int>(c.y)),
            (Rgba{255, 255, 255, 255}));
  // Outside the d_min ring the arena is background.
  const Point far = vp.to_px({8.5, 1.5});
  EXPECT_TRUE(is_background(img.at(static_cast<int>(far.x) + 3, static_cast<int>(far.y) + 3)));
}

TEST_F(RenderTest, ImageIsTheRightWayUp) {
  // Arena y up = image top: a robot near the top of the arena is in the upper rows.
  const int size = 256;
  const ReportView top = parse_report(still_robot({5.0, 8.5}), "top.json");
  const Image img = raster_->draw(build_frame(top, size, *font_, 0.0), *font_);
  const Viewport vp = frame_viewport(top, size);
  const Point c = vp.to_px({5.0, 8.5});
  EXPECT_LT(c.y, size / 3.0f);
  EXPECT_EQ(img.at(static_cast<int>(c.x - vp.scale * 0.5f), static_cast<int>(c.y)),
            robot_colour(0));
  // ... and nothing of it at the mirrored position.
  const Point m = vp.to_px({5.0, 1.5});
  EXPECT_NE(img.at(static_cast<int>(m.x - vp.scale * 0.5f), static_cast<int>(m.y)),
            robot_colour(0));
  // The path plot agrees: the start marker of a robot in the top-left corner is top left.
  const Image plot = raster_->draw(build_path_plot(top, 800, *font_), *font_);
  const Point p = path_plot_viewport(top, 800, *font_).to_px({5.0, 8.5});
  EXPECT_LT(p.y, 400.0f);
  EXPECT_EQ(plot.at(static_cast<int>(p.x) - 2, static_cast<int>(p.y) + 2), robot_colour(0));
}

TEST_F(RenderTest, ContactAppearsRed) {
  json j = still_robot({2.0, 2.0});
  j["contacts"].push_back({{"t", 1.0}, {"a", 1}, {"b", "wall"}, {"point", {7.0, 7.0}}});
  j["collision_free"] = false;
  const ReportView v = parse_report(j, "contact.json");
  auto red_near = [&](const Image& img, Point c, int half) {
    int n = 0;
    for (int y = static_cast<int>(c.y) - half; y <= static_cast<int>(c.y) + half; ++y) {
      for (int x = static_cast<int>(c.x) - half; x <= static_cast<int>(c.x) + half; ++x) {
        n += is_red(img.at(x, y));
      }
    }
    return n;
  };
  const Image frame = raster_->draw(build_frame(v, 256, *font_, 1.0), *font_);
  const Point c = frame_viewport(v, 256).to_px({7.0, 7.0});
  EXPECT_GT(red_near(frame, c, 8), 10);
  // Far from the contact's time the frame shows no red at all.
  const Image later = raster_->draw(build_frame(v, 256, *font_, 4.0), *font_);
  EXPECT_EQ(red_near(later, c, 8), 0);
  const Image plot = raster_->draw(build_path_plot(v, 800, *font_), *font_);
  EXPECT_GT(red_near(plot, path_plot_viewport(v, 800, *font_).to_px({7.0, 7.0}), 5), 5);
  // No robot colour passes for contact red.
  for (std::size_t i = 0; i < 21; ++i) EXPECT_FALSE(is_red(robot_colour(i))) << i;
}

// ---------------------------------------------------------------------------------------------
// Mixed fleets (issue 23): each robot drawn at its own radius

/// Two robots standing still far apart: robot 1 of the fleet's radius (params), robot 2 with its
/// own, larger radius_m (the report's robot key).
constexpr double kFleetRadius = 0.5, kBigRadius = 1.25;
const Vec2 kSmallAt{2.5, 7.5}, kBigAt{6.5, 3.0};

json mixed_fleet_report() {
  json r = still_robot(kSmallAt);
  r["params"]["radius_m"] = kFleetRadius;
  r["robots"].push_back(robot_json(2, kBigAt, kBigAt, 4, 0));
  r["robots"][1]["radius_m"] = kBigRadius;
  return r;
}

/// The outermost step k <= max_px from `c` along the unit vector (ux, uy) whose pixel satisfies
/// `inside` (0 if none): the drawn extent of a ring in that direction.
template <typename Inside>
int extent_px(const Image& img, Point c, double ux, double uy, int max_px, Inside inside) {
  int last = 0;
  for (int k = 1; k <= max_px; ++k) {
    const long x = std::lround(c.x + ux * k), y = std::lround(c.y + uy * k);
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) break;
    if (inside(img.at(static_cast<int>(x), static_cast<int>(y)))) last = k;
  }
  return last;
}

/// The radius [px] of the disk drawn around `c`, from the area of its pixels (those `covered`
/// says are its) below the row `gap_px` under c, clear of a heading line through c: the circular
/// segment beyond distance d has area r^2 acos(d/r) - d sqrt(r^2 - d^2), solved for r. Counting
/// area is exact to a fraction of a pixel, where stepping to the edge is not.
template <typename Covered>
double disk_radius_px(const Image& img, Point c, float gap_px, float r_max_px, Covered covered) {
  const int first_row = static_cast<int>(std::ceil(c.y + gap_px - 0.5f));
  const double d = first_row - c.y;  // the counted rows' top edge, below c
  double area = 0;
  for (int y = first_row; y <= static_cast<int>(c.y + r_max_px) + 2; ++y) {
    for (int x = static_cast<int>(c.x - r_max_px) - 2; x <= static_cast<int>(c.x + r_max_px) + 2;
         ++x) {
      area += covered(img.at(x, y)) ? 1 : 0;
    }
  }
  auto segment = [&](double r) { return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d); };
  double lo = d, hi = r_max_px + 3.0;
  for (int i = 0; i < 60; ++i) (segment((lo + hi) / 2) < area ? lo : hi) = (lo + hi) / 2;
  return lo;
}

/// Light pixels: the background, the grid, faint rings (not a disk or its outline).
bool is_light(Rgba c) {
  return c.r >= 200 && c.g >= 200 && c.b >= 200;
}
/// Pixels carrying a robot's hue (not white, grey or black): its disk or footprint ring.
bool is_tinted(Rgba c) {
  return std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) > 20;
}

TEST(ReportTest, EachRobotsModelIsItsKeysOverTheParams) {
  json j = mixed_fleet_report();
  j["params"]["v_max"] = 0.4;
  j["robots"][1]["v_max"] = 0.25;
  j["robots"][1]["a_max"] = 0.08;
  const ReportView v = parse_report(j, "mixed.json");
  EXPECT_DOUBLE_EQ(v.fleet_model.radius_m, kFleetRadius);
  EXPECT_DOUBLE_EQ(v.fleet_model.v_max, 0.4);
  // Robot 1 sets nothing: the fleet's model; robot 2 its own fields, the rest the fleet's.
  EXPECT_EQ(v.robots[0].model, v.fleet_model);
  EXPECT_DOUBLE_EQ(v.robots[1].model.radius_m, kBigRadius);
  EXPECT_DOUBLE_EQ(v.robots[1].model.v_max, 0.25);
  EXPECT_DOUBLE_EQ(v.robots[1].model.a_max, 0.08);
  EXPECT_DOUBLE_EQ(v.robots[1].model.a_min, v.fleet_model.a_min);
  EXPECT_DOUBLE_EQ(v.robots[1].model.b_max, v.fleet_model.b_max);
  // Limits are the parameters' (radius in (0, 10], ...), named by robot and field.
  j["robots"][1]["radius_m"] = 0;
  EXPECT_NE(expect_report_error(j).find("bad.json: robots[1].radius_m: 0"), std::string::npos)
      << expect_report_error(j);
  EXPECT_NE(expect_report_error(j).find("is out of range [0.01, 10]"), std::string::npos)
      << expect_report_error(j);
  j = mixed_fleet_report();
  j["robots"][0]["b_max"] = "hard";
  EXPECT_NE(expect_report_error(j).find("robots[0].b_max"), std::string::npos);
  j = mixed_fleet_report();
  j["params"]["radius_m"] = 11;
  EXPECT_NE(expect_report_error(j).find("params.radius_m: 11"), std::string::npos)
      << expect_report_error(j);
  j = mixed_fleet_report();
  j["params"].erase("radius_m");
  EXPECT_NE(expect_report_error(j).find("params.radius_m: missing"), std::string::npos);
}

TEST_F(RenderTest, MixedFleetFramesDrawEachDiskAtItsOwnRadius) {
  const ReportView v = parse_report(mixed_fleet_report(), "mixed.json");
  const int size = 512;
  const Image img = raster_->draw(build_frame(v, size, *font_, 1.0), *font_);
  const Viewport vp = frame_viewport(v, size);
  const float r_max = static_cast<float>(kBigRadius) * vp.scale + 3;
  // Disk and outline (not light) below the heading line (it points right, at most 0.22 r wide)
  // and the number (above right).
  auto drawn = [&](Vec2 at) {
    return disk_radius_px(img, vp.to_px(at), 0.2f * static_cast<float>(kFleetRadius) * vp.scale,
                          r_max, [](Rgba c) { return !is_light(c); });
  };
  const double small = drawn(kSmallAt), big = drawn(kBigAt);
  // Each disk at its own radius (the outline straddles the edge), ...
  EXPECT_NEAR(small, kFleetRadius * vp.scale, 1.0);
  EXPECT_NEAR(big, kBigRadius * vp.scale, 1.0);
  // ... so they differ by the radii's difference within a pixel, and in their ratio.
  EXPECT_NEAR(big - small, (kBigRadius - kFleetRadius) * vp.scale, 1.0) << small << " " << big;
  EXPECT_NEAR(big / small, kBigRadius / kFleetRadius, 0.05) << small << " " << big;
}

TEST_F(RenderTest, MixedFleetPathPlotRingsEachRobotAtItsOwnRadius) {
  const ReportView v = parse_report(mixed_fleet_report(), "mixed.json");
  PlotOptions o;
  o.rings = Rings::every_dt;
  const DisplayList dl = build_path_plot(v, o, *font_);
  const Viewport vp = path_plot_viewport(v, o, *font_);
  // The display list that every back end draws: robot k's footprints at its radius.
  std::map<std::string, std::set<float>> ring_radii;
  visit_in_groups(dl, [&](const Command& c, const std::vector<std::string>& groups) {
    const auto* ci = std::get_if<CircleCmd>(&c);
    if (ci && !ci->fill && !groups.empty() && groups.back().starts_with("robot-")) {
      ring_radii[groups.back()].insert(ci->radius);
    }
  });
  EXPECT_EQ(ring_radii["robot-1"], (std::set<float>{disk_radius_px(v.robots[0], vp)}));
  EXPECT_EQ(ring_radii["robot-2"], (std::set<float>{disk_radius_px(v.robots[1], vp)}));
  EXPECT_FLOAT_EQ(disk_radius_px(v.robots[1], vp),
                  static_cast<float>(kBigRadius / kFleetRadius) * disk_radius_px(v.robots[0], vp));

  // Pixels: the outermost pixel of the robot's hue around its start (markers inside, the ring
  // outside), averaged over 16 directions.
  const Image img = raster_->draw(dl, *font_);
  const int limit = static_cast<int>(1.5 * kBigRadius * vp.scale);
  auto ring_edge = [&](Vec2 at) {
    double sum = 0;
    for (int k = 0; k < 16; ++k) {
      const double a = k * std::numbers::pi / 8;
      sum += extent_px(img, vp.to_px(at), std::cos(a), std::sin(a), limit, is_tinted);
    }
    return sum / 16;
  };
  const double small = ring_edge(kSmallAt), big = ring_edge(kBigAt);
  EXPECT_NEAR(small, kFleetRadius * vp.scale, 1.5);
  EXPECT_NEAR(big, kBigRadius * vp.scale, 1.5);
  EXPECT_NEAR(big - small, (kBigRadius - kFleetRadius) * vp.scale, 1.0) << small << " " << big;

  // The SVG and the PDF are written from the same list: the SVG's circles of robot 2 carry its
  // radius.
  TempDir dir;
  write_path_plot(v, o, {"", dir.file("p.svg"), dir.file("p.pdf")});
  const std::string svg = read_all(dir.file("p.svg"));
  const std::size_t at = svg.find("id=\"robot-2\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t r_at = svg.find(" r=\"", at);
  ASSERT_NE(r_at, std::string::npos);
  EXPECT_NEAR(std::stod(svg.substr(r_at + 4)), disk_radius_px(v.robots[1], vp), 0.01);
  EXPECT_GT(fs::file_size(dir.file("p.pdf")), 0u);
}

TEST_F(RenderTest, GridHasOneLinePerMetre) {
  json j = base_report();
  j["robots"] = json::array();
  j["decisions"] = json::array();
  const ReportView v = parse_report(j, "empty.json");
  const int size = 600;
  const Image img = raster_->draw(build_path_plot(v, size, *font_), *font_);
  const Viewport vp = path_plot_viewport(v, size, *font_);
  ASSERT_EQ(path_plot_grid_step(v, size, *font_), 1.0);
  // Along a row in the middle of the arena, between the frame lines, count grey runs.
  const int y = static_cast<int>(vp.to_px({0.0, 5.5}).y);
  const int xa = static_cast<int>(vp.to_px({0.0, 0.0}).x) + 4;
  const int xb = static_cast<int>(vp.to_px({10.0, 0.0}).x) - 4;
  int runs = 0;
  bool in_line = false;
  for (int x = xa; x <= xb; ++x) {
    const bool grey = !is_background(img.at(x, y));
    if (grey && !in_line) ++runs;
    in_line = grey;
  }
  EXPECT_EQ(runs, 9);  // x = 1 .. 9 m
}

TEST_F(RenderTest, TextRendersInsideItsBox) {
  DisplayList dl;
  dl.width = dl.height = 128;
  dl.text("Hello", {20.0f, 60.0f}, 20.0f, Rgba{0, 0, 0, 255});
  const Image img = raster_->draw(dl, *font_);
  const float w = font_->text_width("Hello", 20.0f);
  EXPECT_GT(w, 30.0f);
  int inside = 0, outside = 0;
  for (int y = 0; y < 128; ++y) {
    for (int x = 0; x < 128; ++x) {
      const bool ink = !is_background(img.at(x, y));
      const bool in_box = x >= 18 && x <= 22 + w && y >= 60 - 20 && y <= 62;
      (in_box ? inside : outside) += ink;
    }
  }
  EXPECT_GT(inside, 60);
  EXPECT_EQ(outside, 0);
}

TEST_F(RenderTest, PngRoundTripsThroughStbImage) {
  const ReportView v = parse_report(base_report(), "ok.json");
  const Image img = raster_->draw(build_frame(v, 200, *font_, 3.0), *font_);
  const std::string png = encode_png(img);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(png.data()),
                                            static_cast<int>(png.size()), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 200);
  EXPECT_EQ(std::memcmp(px, img.rgb.data(), img.rgb.size()), 0);
  stbi_image_free(px);
}

TEST_F(RenderTest, SameReportGivesIdenticalBytes) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  PlotOptions o;
  o.size = 300;
  write_path_plot(v, o, dir.file("a.png"), dir.file("a.svg"));
  write_path_plot(v, o, dir.file("b.png"), dir.file("b.svg"));
  EXPECT_EQ(read_all(dir.file("a.png")), read_all(dir.file("b.png")));
  EXPECT_EQ(read_all(dir.file("a.svg")), read_all(dir.file("b.svg")));
  const std::string svg = read_all(dir.file("a.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("#0072b2"), std::string::npos);  // robot 1's colour
  EXPECT_NE(svg.find("Scene test"), std::string::npos);
}

TEST_F(RenderTest, DashedAndThinStrokesDraw) {
  DisplayList dl;
  dl.width = dl.height = 100;
  dl.line({10, 20}, {90, 20}, Stroke{Rgba{0, 0, 0, 255}, 3.0f, Dash::dashed});
  dl.line({10, 50}, {90, 50}, Stroke{Rgba{0, 0, 0, 255}, 0.5f});
  dl.circle({50, 80}, 10, std::nullopt, Stroke{Rgba{0, 0, 0, 255}, 2.0f, Dash::dotted});
  const Image img = raster_->draw(dl, *font_);
  int gaps = 0;
  for (int x = 12; x < 88; ++x) gaps += is_background(img.at(x, 20));
  EXPECT_GT(gaps, 10);  // dashes leave gaps
  EXPECT_LT(gaps, 50);
  EXPECT_FALSE(is_background(img.at(50, 50)));  // a half-pixel line still shows (lighter)
}

// ---------------------------------------------------------------------------------------------
// Outputs and their checks

TEST_F(RenderTest, BadOutputsCreateNothing) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  PlotOptions o;
  o.size = 200;
  EXPECT_THROW(write_path_plot(v, o, dir.file("no/such/dir/p.png"), ""), FileError);
  EXPECT_THROW(write_path_plot(v, o, dir.file("p.png"), dir.file("nodir/p.svg")), FileError);
  o.size = 63;
  EXPECT_THROW(write_path_plot(v, o, dir.file("p.png"), ""), RenderError);
  o.size = 8193;
  EXPECT_THROW(write_path_plot(v, o, dir.file("p.png"), ""), RenderError);
  FrameOptions f;
  f.size = 128;
  f.fps = 0;
  EXPECT_THROW(write_frames(v, f, dir.file(""), ""), RenderError);
  f.fps = 241;
  EXPECT_THROW(write_frames(v, f, dir.file(""), ""), RenderError);
  f.fps = 2;
  // A missing frame folder is created, but only inside an existing folder.
  EXPECT_THROW(write_frames(v, f, dir.file("missing/frames"), ""), FileError);
  f.ffmpeg = "multinav-no-such-ffmpeg";
  try {
    write_frames(v, f, dir.file(""), dir.file("out.mp4"));
    ADD_FAILURE();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("apt-get install ffmpeg"), std::string::npos);
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST_F(RenderTest, WritesOneFramePerStep) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");  // ends at 10 s
  FrameOptions f;
  f.size = 96;
  f.fps = 0.5;
  EXPECT_EQ(frame_count(v, 0.5), 6);  // t = 0, 2, ..., 10
  EXPECT_EQ(write_frames(v, f, dir.file(""), ""), 6);
  EXPECT_EQ(dir.entries(), 6u);
  EXPECT_TRUE(fs::exists(dir.file("frame_00005.png")));
  EXPECT_EQ(frame_path("d", 7, 200000), (fs::path("d") / "frame_000007.png").string());
}

TEST_F(RenderTest, VideoPipesRawFramesToFfmpeg) {
  // A stand-in for ffmpeg: copies its standard input to the last argument (the output file).
  TempDir dir;
  const std::string fake = dir.file("fake-ffmpeg");
  std::ofstream(fake) << "#!/bin/sh\nfor last; do :; done\ncat > \"$last\"\n";
  ::chmod(fake.c_str(), 0755);
  const ReportView v = parse_report(base_report(), "ok.json");
  FrameOptions f;
  f.size = 64;
  f.fps = 0.5;
  f.ffmpeg = fake;
  EXPECT_EQ(write_frames(v, f, "", dir.file("out.mp4")), 6);
  EXPECT_EQ(fs::file_size(dir.file("out.mp4")), 6u * 64 * 64 * 3);
  EXPECT_EQ(dir.entries(), 2u);  // the script and the video: no temporary left
  f.size = 65;
  EXPECT_THROW(write_frames(v, f, "", dir.file("odd.mp4")), RenderError);
}

TEST(FindProgramTest, SearchesPath) {
  EXPECT_FALSE(find_program("sh").empty());
  EXPECT_TRUE(find_program("multinav-surely-not-installed").empty());
  EXPECT_TRUE(find_program("/nonexistent/ffmpeg").empty());
}

// ---------------------------------------------------------------------------------------------
// Training curves

TEST(TrainingCsvTest, ParsesStrictly) {
  const TrainingCurve c = parse_training_csv(
      "generation,best_fitness,mean_fitness\n0,10.5,20\n1,9.25,15\r\n2,8,12.5\n", "c.csv");
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_EQ(c.rows[2].generation, 2);
  EXPECT_DOUBLE_EQ(c.rows[1].best_fitness, 9.25);

  auto error = [](const std::string& text) {
    try {
      parse_training_csv(text, "c.csv");
    } catch (const RenderError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("gen,best,mean\n0,1,2\n").find("c.csv: line 1:"), std::string::npos);
  EXPECT_NE(error("").find("c.csv: line 1:"), std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n").find("no generations"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n1,x,2\n").find("c.csv: line 3:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n0,1,2\n").find("must increase"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1\n").find("c.csv: line 2:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2,3\n").find("c.csv: line 2:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,inf\n").find("finite"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n\n1,1,2\n").find("c.csv: line 3:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n1.5,1,2\n").find("generation"),
            std::string::npos);
}

TEST(TrainingCsvTest, LogScaleOnlyBeyondTwoDecades) {
  const Font font;
  auto has_log = [&](const std::string& csv) {
    const DisplayList dl = build_training_plot(parse_training_csv(csv, "c.csv"), 400, font);
    for (const Command& c : dl.commands) {
      if (const auto* t = std::get_if<TextCmd>(&c);
          t && t->text.find("log scale") != std::string::npos) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has_log("generation,best_fitness,mean_fitness\n0,1000,5000\n1,10,40\n2,1,3\n"));
  EXPECT_FALSE(has_log("generation,best_fitness,mean_fitness\n0,50,90\n1,10,40\n2,1,3\n"));
  EXPECT_FALSE(has_log("generation,best_fitness,mean_fitness\n0,-1000,50\n1,10,40\n"));
}

TEST(TrainingCsvTest, WritesPlot) {
  TempDir dir;
  std::ofstream(dir.file("c.csv")) << "generation,best_fitness,mean_fitness\n0,5,9\n1,4,7\n2,3,6\n";
  PlotOptions o;
  o.size = 256;
  write_training_plot(load_training_csv(dir.file("c.csv")), o, dir.file("c.png"),
                      dir.file("c.svg"));
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(dir.file("c.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, 256);
  stbi_image_free(px);
  EXPECT_THROW(load_training_csv(dir.file("none.csv")), FileError);
}

TEST(TrainingCsvTest, HugeFitnessRangeEndsWithFewTicks) {
  // -9e307 .. 9e307: hi - lo overflows to inf; the tick loop used to spin forever.
  const Font font;
  const TrainingCurve c = parse_training_csv(
      "generation,best_fitness,mean_fitness\n0,-9e307,9e307\n1,9e307,-9e307\n", "huge.csv");
  const DisplayList dl = build_training_plot(c, 400, font);
  std::size_t texts = 0;
  for (const Command& cmd : dl.commands) texts += std::holds_alternative<TextCmd>(cmd);
  EXPECT_LT(texts, 40u);
  EXPECT_GT(texts, 4u);
  EXPECT_EQ(training_tick_count(0, 10, 1), 11);
  EXPECT_EQ(training_tick_count(-1e308, 1e308, 5e307), 5);
  EXPECT_EQ(training_tick_count(-9e307, 9e307, 1.0), 1000);  // bounded, even with a bad step
  EXPECT_EQ(training_tick_count(0, 1, std::numeric_limits<double>::infinity()), 1);
}

// ---------------------------------------------------------------------------------------------
// Batched drawing (issue 14.1: one huge glDrawArrays crashed llvmpipe)

TEST(VertexBatchTest, SplitsIntoWholeTriangles) {
  const auto b = vertex_batches(10, 4);  // 4 -> 3 (whole triangles)
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].first, 0u);
  EXPECT_EQ(b[0].count, 3u);
  EXPECT_EQ(b[3].first, 9u);
  EXPECT_EQ(b[3].count, 1u);
  EXPECT_TRUE(vertex_batches(0, 99).empty());
  EXPECT_EQ(vertex_batches(5, 0).size(), 2u);  // at least one triangle per batch
  std::size_t total = 0;
  for (const VertexRange& r : vertex_batches(1000003, kMaxBatchVertices)) {
    EXPECT_LE(r.count, kMaxBatchVertices);
    total += r.count;
  }
  EXPECT_EQ(total, 1000003u);
  EXPECT_EQ(kMaxBatchVertices % 3, 0u);
}

TEST_F(RenderTest, BatchedDrawLooksTheSame) {
  const ReportView v = parse_report(base_report(), "ok.json");
  const DisplayList dl = build_path_plot(v, 300, *font_);
  const Image one = raster_->draw(dl, *font_);
  Rasterizer small;
  small.set_batch_vertices(3 * 50);  // hundreds of draw calls
  const Image many = small.draw(dl, *font_);
  EXPECT_EQ(one.rgb, many.rgb);
}

// Issue 14.1 leftover: the whole drawing was tessellated into one vertex array before the first
// draw (gigabytes at 150,000 robots with rings), which under `ulimit -v` left Mesa too little to
// draw. The vertices are now drawn as they are made, one batch at a time.
TEST_F(RenderTest, StreamedBatchesBoundTheVertexBufferAndLookTheSame) {
  // Overlapping translucent shapes of every kind, so that a batch drawn out of order or a
  // triangle lost at a batch boundary changes pixels.
  DisplayList dl;
  dl.width = dl.height = 320;
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> pos(0.0f, 320.0f), rad(2.0f, 30.0f);
  auto colour = [&](std::uint8_t a) {
    return Rgba{static_cast<std::uint8_t>(rng() % 256), static_cast<std::uint8_t>(rng() % 256),
                static_cast<std::uint8_t>(rng() % 256), a};
  };
  for (int i = 0; i < 1500; ++i) {
    const Point c{pos(rng), pos(rng)};
    switch (i % 5) {
      case 0:
        dl.circle(c, rad(rng), colour(90), Stroke{colour(160), 1.5f});
        break;
      case 1:
        dl.circle(c, rad(rng), std::nullopt, Stroke{colour(200), 2.0f, Dash::dashed});
        break;
      case 2:
        dl.polyline({c, {pos(rng), pos(rng)}, {pos(rng), pos(rng)}}, Stroke{colour(120), 3.0f});
        break;
      case 3:
        dl.rect(c.x, c.y, c.x + rad(rng), c.y + rad(rng), colour(70), Stroke{colour(255), 1.0f});
        break;
      default:
        dl.text("batch " + std::to_string(i), c, 11.0f, colour(230));
    }
  }
  Rasterizer whole;  // the default batch holds the whole drawing: one draw call
  const Image one = whole.draw(dl, *font_);
  constexpr std::size_t kBatch = 3 * 1000;
  Rasterizer small;
  small.set_batch_vertices(kBatch);
  const Image many = small.draw(dl, *font_);
  // The drawing needs many batches (the default buffer held all of it at once) ...
  ASSERT_GT(whole.peak_vertex_buffer(), 50 * kBatch);
  ASSERT_LE(whole.peak_vertex_buffer(), kMaxBatchVertices);
  // ... but the batched rasterizer never held more than one, and the pixels are the same.
  EXPECT_LE(small.peak_vertex_buffer(), kBatch);
  EXPECT_GT(small.peak_vertex_buffer(), 0u);
  EXPECT_EQ(one.rgb, many.rgb);
  EXPECT_EQ(encode_png(one), encode_png(many));
  int ink = 0;
  for (int y = 0; y < one.height; ++y) {
    for (int x = 0; x < one.width; ++x) ink += !is_background(one.at(x, y));
  }
  EXPECT_GT(ink, one.width * one.height / 2);  // the comparison is not of two blank images
  // A rasterizer reused with a smaller batch draws the same.
  whole.set_batch_vertices(kBatch);
  EXPECT_EQ(whole.draw(dl, *font_).rgb, one.rgb);
}

// ---------------------------------------------------------------------------------------------
// Figures: physical sizes, presets, crowds, SVG groups, PDF

/// A report of `n` robots moving on parallel lines in a 20 x 10 m arena.
json crowd_report(int n) {
  json r = base_report();
  r["arena"] = {20.0, 10.0};
  r["robots"] = json::array();
  r["decisions"] = json::array();
  for (int i = 0; i < n; ++i) {
    const double y = 0.5 + 9.0 * i / std::max(1, n - 1);
    r["robots"].push_back(robot_json(i + 1, {1, y}, {19, y}, 10, 0));
  }
  return r;
}

/// Checks that `text` is well-formed XML (a small strict parser: tags nest, attributes are
/// quoted, entities known, no character XML forbids, valid UTF-8) and collects the group ids.
struct XmlCheck {
  bool ok = true;
  std::string error;
  std::vector<std::string> group_ids;
};

XmlCheck check_xml(const std::string& x) {
  XmlCheck r;
  auto fail = [&](const std::string& why, std::size_t at) {
    if (r.ok) r.error = why + " at byte " + std::to_string(at);
    r.ok = false;
  };
  if (valid_text(x) != x) fail("invalid UTF-8 or forbidden character", 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto c = static_cast<unsigned char>(x[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') fail("control character", i);
  }
  auto entity_ok = [&](std::size_t at) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
      if (x.compare(at, std::strlen(e), e) == 0) return true;
    }
    return false;
  };
  std::vector<std::string> stack;
  std::size_t i = 0;
  while (i < x.size() && r.ok) {
    if (x[i] != '<') {
      if (x[i] == '&' && !entity_ok(i)) fail("bad entity", i);
      ++i;
      continue;
    }
    if (x.compare(i, 2, "<?") == 0) {
      i = x.find("?>", i);
      if (i == std::string::npos) {
        fail("unterminated <?", 0);
        break;
      }
      i += 2;
      continue;
    }
    const bool closing = x.compare(i, 2, "</") == 0;
    const std::size_t j = i + (closing ? 2 : 1);
    std::size_t k = j;
    while (k < x.size() && (std::isalnum(static_cast<unsigned char>(x[k])) || x[k] == '-')) ++k;
    const std::string name = x.substr(j, k - j);
    if (name.empty()) fail("empty tag name", i);
    if (closing) {
      if (stack.empty() || stack.back() != name || k >= x.size() || x[k] != '>') {
        fail("mismatched </" + name, i);
      }
      if (!stack.empty()) stack.pop_back();
      i = k + 1;
      continue;
    }
    std::string id;
    while (r.ok) {
      while (k < x.size() && std::isspace(static_cast<unsigned char>(x[k]))) ++k;
      if (k >= x.size()) {
        fail("unterminated tag", i);
        break;
      }
      if (x[k] == '>' || x.compare(k, 2, "/>") == 0) break;
      const std::size_t a = k;
      while (k < x.size() && x[k] != '=' && !std::isspace(static_cast<unsigned char>(x[k]))) ++k;
      const std::string attr = x.substr(a, k - a);
      if (k + 1 >= x.size() || x[k] != '=' || x[k + 1] != '"') {
        fail("unquoted attribute " + attr, k);
        break;
      }
      const std::size_t end = x.find('"', k + 2);
      if (end == std::string::npos) {
        fail("unterminated attribute", k);
        break;
      }
      const std::string value = x.substr(k + 2, end - k - 2);
      if (value.find('<') != std::string::npos) fail("< in attribute", k);
      for (std::size_t q = value.find('&'); q != std::string::npos; q = value.find('&', q + 1)) {
        if (!entity_ok(k + 2 + q)) fail("bad entity in attribute", k);
      }
      if (value.find("inf") != std::string::npos || value.find("nan") != std::string::npos) {
        fail("non-finite number in " + attr, k);
      }
      if (attr == "id") id = value;
      k = end + 1;
    }
    if (!r.ok) break;
    if (name == "g") r.group_ids.push_back(id);
    if (x[k] == '>') {
      stack.push_back(name);
      i = k + 1;
    } else {
      i = k + 2;
    }
  }
  if (r.ok && !stack.empty()) fail("unclosed <" + stack.back() + ">", x.size());
  return r;
}

/// Smallest text size [px] of the texts outside marker groups (robot numbers), and the sizes of
/// the tick labels "0" (x and y axes).
struct TextSizes {
  float smallest = 1e9f;
  std::vector<float> zero_labels;
};
TextSizes text_sizes(const DisplayList& dl) {
  TextSizes t;
  visit_in_groups(dl, [&](const Command& c, const std::vector<std::string>& groups) {
    if (const auto* tx = std::get_if<TextCmd>(&c)) {
      const bool marker = !groups.empty() && groups.back().ends_with("-markers");
      if (!marker) t.smallest = std::min(t.smallest, tx->size_px);
      if (tx->text == "0" && !groups.empty() && groups.back() == "axes") {
        t.zero_labels.push_back(tx->size_px);
      }
    }
  });
  return t;
}

TEST(FigureTest, PresetsAndSizesResolveAndAreChecked) {
  PlotOptions o;
  FigureSize f = resolve_figure(o);
  EXPECT_EQ(f.width_px, 1600);  // the page preset keeps the old default width
  o.figure = FigurePreset::column;
  f = resolve_figure(o);
  EXPECT_EQ(f.width_px, 1050);
  EXPECT_DOUBLE_EQ(f.dpi, 300);
  EXPECT_GE(f.tick_pt, 7.0);
  o.width_in = 3.5;
  o.dpi = 600;
  EXPECT_EQ(resolve_figure(o).width_px, 2100);
  o.size = 700;  // pixels and inches given: dpi follows
  EXPECT_DOUBLE_EQ(resolve_figure(o).dpi, 200);
  auto error = [](PlotOptions p) {
    try {
      resolve_figure(p);
    } catch (const RenderError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PlotOptions bad;
  bad.width_in = 0.5;
  EXPECT_NE(error(bad).find("--width-in"), std::string::npos);
  bad.width_in = std::nan("");
  EXPECT_NE(error(bad).find("--width-in"), std::string::npos);
  bad = {};
  bad.dpi = 5000;
  EXPECT_NE(error(bad).find("--dpi"), std::string::npos);
  bad = {};
  bad.width_in = 40;
  bad.dpi = 1200;  // 48000 px
  EXPECT_NE(error(bad).find("px wide"), std::string::npos);
  bad = {};
  bad.size = 10;
  EXPECT_NE(error(bad).find("out of range"), std::string::npos);
  EXPECT_EQ(parse_figure_preset("slide"), FigurePreset::slide);
  EXPECT_THROW(parse_figure_preset("poster"), RenderError);
  EXPECT_EQ(parse_rings("key-moments"), Rings::key_moments);
  EXPECT_THROW(parse_rings("some"), RenderError);
  EXPECT_EQ(parse_colour_by("speed"), ColourBy::speed);
  EXPECT_THROW(parse_colour_by("mood"), RenderError);
  EXPECT_EQ(parse_robot_list("1,4,7"), (std::vector<int>{1, 4, 7}));
  EXPECT_EQ(parse_robot_list("3-5,1"), (std::vector<int>{1, 3, 4, 5}));
  EXPECT_EQ(parse_robot_list("-2--1"), (std::vector<int>{-2, -1}));
  for (const char* t : {"", "1,", "a", "5-1", "1-99999999", "1.5"}) {
    EXPECT_THROW(parse_robot_list(t), RenderError) << t;
  }
}

TEST_F(RenderTest, TextSizesAreInPointsAtTheChosenSize) {
  const ReportView v = parse_report(base_report(), "ok.json");
  for (const FigurePreset preset : {FigurePreset::column, FigurePreset::page}) {
    PlotOptions o;
    o.figure = preset;
    const FigureSize f = resolve_figure(o);
    const DisplayList dl = build_path_plot(v, o, *font_);
    EXPECT_EQ(dl.width, f.width_px);
    const TextSizes t = text_sizes(dl);
    ASSERT_EQ(t.zero_labels.size(), 2u);
    for (float s : t.zero_labels) EXPECT_NEAR(s, f.tick_pt * f.dpi / 72.0, 0.01);
    EXPECT_GE(t.smallest, 7.0 * f.dpi / 72.0 - 0.01);  // nothing but robot numbers below 7 pt
  }
  // 3.5 in wide at the page preset's text sizes (the issue's `--width-in 3.5`): still >= 7 pt.
  PlotOptions o;
  o.width_in = 3.5;
  const FigureSize f = resolve_figure(o);
  EXPECT_GE(text_sizes(build_path_plot(v, o, *font_)).smallest, 7.0 * f.dpi / 72.0 - 0.01);

  // Pixels: a 7 pt digit at 300 dpi is 29.2 px (em); its ink is the digit height, ~0.73 em.
  const float em = 7.0f * 300.0f / 72.0f;
  DisplayList dl;
  dl.width = dl.height = 80;
  dl.text("0", {20.0f, 60.0f}, em, Rgba{0, 0, 0, 255});
  const Image img = raster_->draw(dl, *font_);
  int top = -1, bottom = -1;
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 80; ++x) {
      if (img.at(x, y).r < 128) {
        if (top < 0) top = y;
        bottom = y;
      }
    }
  }
  ASSERT_GE(top, 0);
  EXPECT_NEAR(static_cast<float>(bottom - top + 1), 0.73f * em, 2.0f);
}

TEST_F(RenderTest, HeightFollowsTheArenaWithTightMargins) {
  const ReportView wide = parse_report(crowd_report(3), "wide.json");  // 20 x 10 m
  PlotOptions o;
  const DisplayList dl = build_path_plot(wide, o, *font_);
  const Viewport vp = path_plot_viewport(wide, o, *font_);
  EXPECT_GT(vp.scale, 0.0f);
  EXPECT_LT(dl.height, dl.width);  // not square
  const Image img = raster_->draw(dl, *font_);
  auto blank_row = [&](int y) {
    for (int x = 0; x < img.width; ++x) {
      if (!is_background(img.at(x, y))) return false;
    }
    return true;
  };
  int blank_top = 0, blank_bottom = 0;
  while (blank_top < img.height && blank_row(blank_top)) ++blank_top;
  while (blank_bottom < img.height && blank_row(img.height - 1 - blank_bottom)) ++blank_bottom;
  // The old square layout left about 18 % of the height blank.
  EXPECT_LT(blank_top + blank_bottom, img.height * 0.05) << blank_top << " + " << blank_bottom;
}

TEST_F(RenderTest, PaletteHasTwelveDistinctColoursThenDashes) {
  for (std::size_t i = 0; i < kPaletteSize; ++i) {
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(robot_colour(i), robot_colour(j)) << i << j;
    EXPECT_EQ(robot_dash(i), Dash::solid);
    EXPECT_FALSE(is_red(robot_colour(i)));
  }
  EXPECT_GE(kPaletteSize, 12u);
  EXPECT_EQ(robot_dash(kPaletteSize), Dash::dashed);
  EXPECT_EQ(robot_colour(kPaletteSize), robot_colour(0));
}

TEST_F(RenderTest, CrowdsDropPerRobotLegendAndThinOut) {
  auto legend_texts = [&](const DisplayList& dl) {
    std::vector<std::string> out;
    bool in_legend = false;
    for (const Command& c : dl.commands) {
      if (const auto* g = std::get_if<GroupCmd>(&c)) in_legend = g->id == "legend";
      if (const auto* t = std::get_if<TextCmd>(&c); t && in_legend) out.push_back(t->text);
    }
    return out;
  };
  auto count_prefix = [](const std::vector<std::string>& v, const std::string& p) {
    return std::count_if(v.begin(), v.end(),
                         [&](const std::string& s) { return s.starts_with(p); });
  };
  auto path_width = [](const DisplayList& dl) {
    for (const Command& c : dl.commands) {
      if (const auto* pl = std::get_if<PolylineCmd>(&c); pl && pl->points.size() > 10) {
        return pl->stroke.width;
      }
    }
    return 0.0f;
  };
  const ReportView few = parse_report(crowd_report(5), "few.json");
  const ReportView many = parse_report(crowd_report(100), "many.json");
  PlotOptions o;
  const DisplayList a = build_path_plot(few, o, *font_);
  const DisplayList b = build_path_plot(many, o, *font_);
  EXPECT_EQ(count_prefix(legend_texts(a), "3: "), 1);
  EXPECT_EQ(count_prefix(legend_texts(b), "3: "), 0);
  EXPECT_EQ(count_prefix(legend_texts(b), "path of a robot (100)"), 1);
  EXPECT_LT(path_width(b), path_width(a));
  // Rings: every dT for few robots, only key moments (none here) for many.
  auto circles = [](const DisplayList& dl) {
    return std::count_if(dl.commands.begin(), dl.commands.end(), [](const Command& c) {
      const auto* ci = std::get_if<CircleCmd>(&c);
      return ci && !ci->fill;
    });
  };
  EXPECT_GE(circles(a), 5 * 6);  // 6 interval boundaries in 10 s at dT 2 s
  EXPECT_LT(circles(b), 10);
  o.rings = Rings::none;
  EXPECT_LT(circles(build_path_plot(few, o, *font_)), 5);
  // A subset: its robots in the legend, the rest one faint entry.
  o.rings = Rings::automatic;
  o.robots = parse_robot_list("1-3");
  const auto texts = legend_texts(build_path_plot(many, o, *font_));
  EXPECT_EQ(count_prefix(texts, "2: "), 1);
  EXPECT_EQ(count_prefix(texts, "50: "), 0);
  EXPECT_EQ(count_prefix(texts, "other robots (97)"), 1);
  o.robots = {1000};
  EXPECT_THROW(check_robot_subset(many, o), RenderError);
  // Colour by speed: a colour bar with its title.
  o.robots.clear();
  o.colour_by = ColourBy::speed;
  const DisplayList s = build_path_plot(few, o, *font_);
  bool bar = false;
  for (const Command& c : s.commands) {
    if (const auto* t = std::get_if<TextCmd>(&c)) bar = bar || t->text == "speed [m/s]";
  }
  EXPECT_TRUE(bar);
}

TEST_F(RenderTest, SvgIsGroupedPerRobotAndValid) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  write_path_plot(v, PlotOptions{}, "", dir.file("p.svg"));
  const XmlCheck x = check_xml(read_all(dir.file("p.svg")));
  ASSERT_TRUE(x.ok) << x.error;
  for (const char* id : {"robots", "robot-1", "robot-2", "robot-1-markers", "robot-2-markers",
                         "legend", "title", "axes"}) {
    EXPECT_NE(std::find(x.group_ids.begin(), x.group_ids.end(), id), x.group_ids.end()) << id;
  }
  EXPECT_NE(read_all(dir.file("p.svg")).find("width=\"460.8pt\""), std::string::npos);
}

TEST_F(RenderTest, SvgStaysValidForHostileNamesAndNumbers) {
  // Issue 14.10: a scene name with U+0000 and other control characters, and invalid UTF-8.
  json j = base_report();
  j["scene"] = std::string("a\0b\x01<&>\"\x7f\xff", 10) + "\u00e9";
  const ReportView v = parse_report(j, "ctl.json");
  const std::string svg = to_svg(build_path_plot(v, 400, *font_));
  const XmlCheck x = check_xml(svg);
  EXPECT_TRUE(x.ok) << x.error;
  EXPECT_NE(svg.find("Scene a\xef\xbf\xbd"
                     "b\xef\xbf\xbd&lt;&amp;&gt;&quot;"),
            std::string::npos);
  // A sample at x = 1e308 (no run writes one) is refused, naming the field.
  json far = base_report();
  far["robots"][0]["path"][1][1] = 1e308;
  EXPECT_NE(expect_report_error(far).find("robots[0].path[1][1]"), std::string::npos);
  // And the SVG writer never writes a non-finite number, whatever the list holds.
  DisplayList dl;
  dl.width = dl.height = 10;
  dl.polyline({{std::numeric_limits<float>::infinity(), std::nanf("")}, {1e30f, -1e30f}}, Stroke{});
  dl.circle({0, 0}, std::numeric_limits<float>::infinity(), std::nullopt, Stroke{});
  dl.begin_group("unbalanced");
  EXPECT_TRUE(check_xml(to_svg(dl)).ok) << check_xml(to_svg(dl)).error;
}

/// Output of a shell command, and its exit status.
std::pair<std::string, int> run_command(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {"", -1};
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST_F(RenderTest, PdfParsesWithTheRightPageSizeAndRealText) {
  if (find_program("pdfinfo").empty() || find_program("pdftoppm").empty() ||
      find_program("pdftotext").empty()) {
    GTEST_SKIP() << "poppler-utils (pdfinfo, pdftoppm, pdftotext) not installed";
  }
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  PlotOptions o;
  o.width_in = 3.5;
  PlotOutputs out;
  out.pdf = dir.file("p.pdf");
  out.png = dir.file("p.png");
  write_path_plot(v, o, out);
  const FigureSize f = resolve_figure(o);
  const DisplayList dl = build_path_plot(v, o, *font_);
  const auto [info, rc] = run_command("pdfinfo '" + out.pdf + "' 2>&1");
  ASSERT_EQ(rc, 0) << info;
  const std::size_t at = info.find("Page size:");
  ASSERT_NE(at, std::string::npos) << info;
  double w_pt = 0, h_pt = 0;
  ASSERT_EQ(std::sscanf(info.c_str() + at, "Page size: %lf x %lf pts", &w_pt, &h_pt), 2) << info;
  EXPECT_NEAR(w_pt, 3.5 * 72, 0.01);  // 3.5 in
  EXPECT_NEAR(h_pt, dl.height / f.px_per_pt(), 0.01);
  EXPECT_NE(info.find("Pages:           1"), std::string::npos);
  // Text stays text: the reader extracts the title and tick labels.
  const auto [text, rc2] = run_command("pdftotext '" + out.pdf + "' - 2>&1");
  EXPECT_EQ(rc2, 0);
  EXPECT_NE(text.find("Scene test"), std::string::npos) << text;
  EXPECT_NE(text.find("x [m]"), std::string::npos);
  // A real reader rasterizes it at the figure's resolution to the PNG's size.
  const auto [ppm, rc3] = run_command("pdftoppm -png -r " + std::to_string(f.dpi) + " '" + out.pdf +
                                      "' '" + dir.file("r") + "' 2>&1");
  ASSERT_EQ(rc3, 0) << ppm;
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(dir.file("r-1.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_NEAR(w, dl.width, 1);
  EXPECT_NEAR(h, dl.height, 1);
  stbi_image_free(px);
  // Same report, same bytes.
  const std::string first = read_all(out.pdf);
  write_path_plot(v, o, out);
  EXPECT_EQ(read_all(out.pdf), first);
}

TEST_F(RenderTest, BadFigureOptionsWriteNothing) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  PlotOutputs out;
  out.png = dir.file("p.png");
  out.pdf = dir.file("p.pdf");
  PlotOptions o;
  o.dpi = 10;
  EXPECT_THROW(write_path_plot(v, o, out), RenderError);
  o = {};
  o.robots = {99};
  EXPECT_THROW(write_path_plot(v, o, out), RenderError);
  o = {};
  out.svg = dir.file("nodir/p.svg");
  EXPECT_THROW(write_path_plot(v, o, out), FileError);
  EXPECT_EQ(dir.entries(), 0u);
  EXPECT_EQ(plot_outputs("a.PDF", "").pdf, "a.PDF");
  EXPECT_EQ(plot_outputs("a.svg", "").svg, "a.svg");
  EXPECT_EQ(plot_outputs("a.png", "b.svg").svg, "b.svg");
  EXPECT_THROW(plot_outputs("a.svg", "b.svg"), RenderError);
}

TEST_F(RenderTest, FrameFolderIsCreatedAfterTheChecks) {
  TempDir dir;
  const ReportView v = parse_report(base_report(), "ok.json");
  FrameOptions f;
  f.size = 64;
  f.fps = 0.5;
  long calls = 0;
  f.progress = [&](long done, long total) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, 6);
  };
  EXPECT_EQ(write_frames(v, f, dir.file("new/"), ""), 6);
  EXPECT_EQ(calls, 6);
  EXPECT_TRUE(fs::exists(dir.file("new/frame_00005.png")));
  // A bad fps is found before the folder is made.
  f.fps = 0;
  EXPECT_THROW(write_frames(v, f, dir.file("other"), ""), RenderError);
  EXPECT_FALSE(fs::exists(dir.file("other")));
  std::ofstream(dir.file("file")) << "x";
  f.fps = 1;
  EXPECT_THROW(write_frames(v, f, dir.file("file"), ""), FileError);
}

TEST_F(RenderTest, VideoAsksForFaststartInMp4) {
  TempDir dir;
  const std::string fake = dir.file("fake-ffmpeg");
  // Records its arguments, writes the output (the last argument).
  std::ofstream(fake) << "#!/bin/sh\necho \"$@\" > '" << dir.file("args") << "'\n"
                      << "for last; do :; done\ncat > \"$last\"\n";
  ::chmod(fake.c_str(), 0755);
  const ReportView v = parse_report(base_report(), "ok.json");
  FrameOptions f;
  f.size = 64;
  f.fps = 0.5;
  f.ffmpeg = fake;
  write_frames(v, f, "", dir.file("out.mp4"));
  EXPECT_NE(read_all(dir.file("args")).find("-movflags +faststart"), std::string::npos);
  write_frames(v, f, "", dir.file("out.webm"));
  EXPECT_EQ(read_all(dir.file("args")).find("-movflags"), std::string::npos);
}

// Property (issue 14): any report that parses renders to PNG, SVG (valid XML), PDF and frames;
// anything else is refused with a ReportError (exit 2). Random reports with extreme but
// parseable values: huge and tiny arenas, coordinates at the limits, hostile names.
TEST_F(RenderTest, AnyParsedReportRendersEverywhere) {
  std::mt19937 rng(12345);
  auto pick = [&](std::initializer_list<double> v) {
    return *(v.begin() + std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng));
  };
  TempDir dir;
  int rendered = 0, refused = 0;
  for (int trial = 0; trial < 16; ++trial) {
    json j = base_report();
    j["arena"] = {pick({1e-6, 0.5, 10, 1e6}), pick({1e-3, 10, 1e6})};
    j["params"]["dt_s"] = pick({1e-3, 2, 1e9});
    j["params"]["radius_m"] = pick({0, 1, 10});  // 10 m: the parameter's limit
    j["scene"] = trial % 2 ? std::string("n\0\x1f\xfe", 4) : std::string("ok");
    j["robots"][0]["path"][1][1] = pick({-1e9, 0, 1e9, 2e9, 1e308});
    j["robots"][1]["path"][0][2] = pick({-5, 3, 1e9});
    j["end_time_s"] = pick({0, 10, 1e6});
    ReportView v;
    try {
      v = parse_report(j, "random.json");
    } catch (const ReportError&) {
      ++refused;
      continue;
    }
    PlotOptions o;
    o.figure = trial % 3 == 0 ? FigurePreset::column : FigurePreset::page;
    PlotOutputs out{dir.file("p.png"), dir.file("p.svg"), dir.file("p.pdf")};
    ASSERT_NO_THROW(write_path_plot(v, o, out)) << j.dump();
    EXPECT_TRUE(check_xml(read_all(out.svg)).ok) << check_xml(read_all(out.svg)).error;
    EXPECT_NO_THROW(raster_->draw(build_frame(v, 96, *font_, v.end_time_s / 2), *font_));
    ++rendered;
  }
  EXPECT_GT(rendered, 5);
  EXPECT_GT(refused, 0);
}

}  // namespace
// Issue 12: the renderer's libraries are opened on first use; a missing one is bad input (exit 2
// in the CLI) with a message naming the library and the package to install.
TEST(DynlibTest, MissingLibraryIsARenderErrorNamingThePackage) {
  try {
    open_library({"libmultinav-no-such-library.so.1"}, "the test renderer", "libtest-package");
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cannot load the test renderer (libmultinav-no-such-library.so.1)"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("install libtest-package"), std::string::npos) << msg;
  }
  void* libc = open_library({"libc.so.6"}, "libc", "libc6");
  EXPECT_NE(library_symbol(libc, "strlen", "libc"), nullptr);
  EXPECT_THROW(library_symbol(libc, "multinav_no_such_symbol", "libc"), RenderError);
}

}  // namespace multinav::render
