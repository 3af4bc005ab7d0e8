// Tests of the render library on small synthetic reports: report validation, pixel placement and
// colours, orientation, grid, text, PNG round trip, determinism, output safety, training CSVs.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <nlohmann/json.hpp>

#include "render/display_list.hpp"
#include "render/drawings.hpp"
#include "render/font.hpp"
#include "render/rasterizer.hpp"
#include "render/render.hpp"
#include "scenes/file_io.hpp"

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
  EXPECT_NE(expect_report_error(j).find("missing key \"arena\""), std::string::npos);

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

  EXPECT_NE(expect_report_error(json::array()).find("JSON object"), std::string::npos);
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
  const PathSample s = sample_at(v.robots[0], 2.25);
  EXPECT_NEAR(s.pos.x(), 2.0 + 6.0 * 0.225, 1e-9);
  EXPECT_NEAR(s.pos.y(), 2.0 + 6.0 * 0.225, 1e-9);
  const PathSample after = sample_at(v.robots[0], 100.0);
  EXPECT_DOUBLE_EQ(after.pos.x(), 8.0);
  const PathSample before = sample_at(v.robots[0], -1.0);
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
  EXPECT_NE(error("gen,best,mean\n0,1,2\n").find("c.csv:1:"), std::string::npos);
  EXPECT_NE(error("").find("c.csv:1:"), std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n").find("no generations"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n1,x,2\n").find("c.csv:3:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n0,1,2\n").find("must increase"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1\n").find("c.csv:2:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2,3\n").find("c.csv:2:"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,inf\n").find("finite"),
            std::string::npos);
  EXPECT_NE(error("generation,best_fitness,mean_fitness\n0,1,2\n\n1,1,2\n").find("c.csv:3:"),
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

}  // namespace
}  // namespace multinav::render
