// The HTML viewer without a browser: path decimation reproduces every dropped sample, the page
// carries the data and code inline and names no network resource, a scene name cannot break out of
// the data block, and `multinav view` rejects bad input with exit 2, writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_util.hpp"
#include "render/drawings.hpp"
#include "render/render.hpp"
#include "render/viewer/viewer.hpp"
#include "render/viewer/viewer_assets.hpp"

namespace multinav::test {
namespace {

using render::PathSampleView;

/// Interpolates a decimated path at t as the page does (linear; headings the short way round).
PathSampleView interpolate(const std::vector<PathSampleView>& path,
                           const std::vector<std::size_t>& kept, double t) {
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    const PathSampleView& a = path[kept[k]];
    const PathSampleView& b = path[kept[k + 1]];
    if (t >= a.t_s && t <= b.t_s) {
      const double f = (t - a.t_s) / (b.t_s - a.t_s);
      PathSampleView s;
      s.t_s = t;
      s.pos = a.pos + f * (b.pos - a.pos);
      s.heading_deg = a.heading_deg + f * std::remainder(b.heading_deg - a.heading_deg, 360.0);
      return s;
    }
  }
  return path[kept.back()];
}

TEST(ViewerDecimation, StraightSteadyStretchKeepsTwoSamples) {
  std::vector<PathSampleView> path;
  for (int i = 0; i <= 100; ++i) path.push_back({0.25 * i, Vec2(1.0 + 0.1 * i, 2.0), 0.0});
  EXPECT_EQ(viewer::kept_samples(path), (std::vector<std::size_t>{0, 100}));
}

TEST(ViewerDecimation, EveryDroppedSampleIsReproducedWithinTheReportsRounding) {
  // A straight run, a wait, a quarter circle, and a heading wrap at +-180 degrees.
  std::vector<PathSampleView> path;
  double t = 0.0;
  for (int i = 0; i < 40; ++i, t += 0.25) path.push_back({t, Vec2(0.2 * i, 0.0), 0.0});
  for (int i = 0; i < 20; ++i, t += 0.25) path.push_back({t, Vec2(8.0, 0.0), 0.0});
  for (int i = 0; i < 40; ++i, t += 0.25) {
    const double a = i * M_PI / 80;
    path.push_back({t, Vec2(8.0 + 3.0 * std::sin(a), 3.0 - 3.0 * std::cos(a)), a * 180 / M_PI});
  }
  for (int i = 0; i < 10; ++i, t += 0.25) path.push_back({t, Vec2(12.0, 3.0), 175.0 + 1.0 * i});
  const std::vector<std::size_t> kept = viewer::kept_samples(path);
  ASSERT_EQ(kept.front(), 0u);
  ASSERT_EQ(kept.back(), path.size() - 1);
  EXPECT_LT(kept.size(), path.size() / 2) << "straight and waiting stretches must shrink";
  EXPECT_GT(kept.size(), 10u) << "the curve must keep its samples";
  for (const PathSampleView& s : path) {
    const PathSampleView p = interpolate(path, kept, s.t_s);
    EXPECT_LE((p.pos - s.pos).cwiseAbs().maxCoeff(), viewer::kPositionTolerance_m) << s.t_s;
    EXPECT_LE(std::abs(std::remainder(p.heading_deg - s.heading_deg, 360.0)),
              viewer::kHeadingTolerance_deg)
        << s.t_s;
  }
}

nlohmann::json small_report(const std::string& scene_name) {
  nlohmann::json path = nlohmann::json::array();
  for (int i = 0; i <= 8; ++i) path.push_back({0.5 * i, 1.0 + 0.5 * i, 1.0, 0.0});
  nlohmann::json r = {{"format", "multinav-report/1"},
                      {"scene", scene_name},
                      {"planner", "pfm"},
                      {"strategy", 2},
                      {"preset", "safe"},
                      {"arena", {10.0, 10.0}},
                      {"params", {{"dt_s", 2.0}, {"d_min_m", 3.2}, {"radius_m", 0.5}}},
                      {"collision_free", true},
                      {"all_reached", true},
                      {"end_time_s", 4.0},
                      {"robots",
                       {{{"id", 7},
                         {"start", {1.0, 1.0}},
                         {"goal", {5.0, 1.0}},
                         {"reached", true},
                         {"travel_time_s", 4.0},
                         {"straight_line_time_s", 3.5},
                         {"violations", 0},
                         {"path", path}}}},
                      {"contacts", nlohmann::json::array()},
                      {"decisions",
                       {{{"interval", 0},
                         {"round", 0},
                         {"robot", 7},
                         {"critical", nullptr},
                         {"distance_m", nullptr},
                         {"angle_deg", nullptr},
                         {"deviation_deg", 1.25},
                         {"accel", 0.5},
                         {"role", "free"}}}}};
  return r;
}

TEST(ViewerPage, CarriesCodeAndDataInlineAndNamesNoNetworkResource) {
  const render::ReportView report = render::parse_report(small_report("demo"), "demo.json");
  const std::string page = viewer::viewer_html(report);
  EXPECT_EQ(page.find("@viewer-data@"), std::string::npos);
  EXPECT_EQ(page.find("@viewer-tables@"), std::string::npos);
  EXPECT_EQ(page.find("/*@"), std::string::npos) << "every slot of the template is filled";
  ASSERT_GE(viewer::page_assets().size(), 2u);
  std::size_t previous = 0;
  for (const viewer::PageAsset& asset : viewer::page_assets()) {
    // Each file once, in the listed order; the inlined code must not end its own element.
    const std::size_t at = page.find(std::string(asset.text.substr(0, 200)));
    EXPECT_NE(at, std::string::npos) << asset.name;
    EXPECT_GT(at, previous) << asset.name << " comes after the file before it";
    previous = at;
    EXPECT_EQ(std::string(asset.text).find(asset.name.ends_with(".css") ? "</style" : "</script"),
              std::string::npos)
        << asset.name;
  }
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
  for (const char* remote : {"http:", "https:", "//cdn", "src=\"", "@import", "url("}) {
    EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  }
}

/// The #viewer-tables block of a page, parsed.
nlohmann::json page_tables(const std::string& page) {
  const std::string open = "id=\"viewer-tables\">";
  const std::size_t begin = page.find(open);
  const std::size_t end = page.find("</script>", begin);
  if (begin == std::string::npos || end == std::string::npos) return nullptr;
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST(ViewerPage, ItsPaletteAndLineStylesAreThePlots) {
  const render::ReportView report = render::parse_report(small_report("demo"), "demo.json");
  const nlohmann::json tables = page_tables(viewer::viewer_html(report));
  ASSERT_TRUE(tables.is_object());
  const std::size_t colours = tables["palette"].size();
  const std::size_t styles = tables["line_styles"].get<std::size_t>();
  ASSERT_GT(colours, 0u);
  // The page gives robot i the colour palette[i % colours] and the line style
  // (i / colours) % styles (render/viewer/model.js): the path plot's robot_colour and robot_dash.
  for (std::size_t i = 0; i < 2 * colours * styles; ++i) {
    const std::string css = tables["palette"][i % colours];
    ASSERT_EQ(css.size(), 7u) << css;
    const render::Rgba rgb = render::rgb_hex(std::stoul(css.substr(1), nullptr, 16));
    EXPECT_EQ(rgb, render::robot_colour(i)) << "robot " << i << ": " << css;
    EXPECT_EQ((i / colours) % styles, static_cast<std::size_t>(render::robot_dash(i))) << i;
  }
  EXPECT_EQ(
      render::rgb_hex(std::stoul(tables["contact"].get<std::string>().substr(1), nullptr, 16)),
      render::kContactRed);
}

TEST(ViewerPage, RoleCodesIndexTheRoleNamesItCarries) {
  nlohmann::json source = small_report("demo");
  source["decisions"][0]["role"] = "partial";
  const render::ReportView report = render::parse_report(source, "demo.json");
  const nlohmann::json tables = page_tables(viewer::viewer_html(report));
  ASSERT_TRUE(tables.is_object());
  const nlohmann::json data = nlohmann::json::parse(viewer::viewer_data_json(report));
  const int code = data["decisions"]["role"][0];
  ASSERT_GE(code, 0);
  ASSERT_LT(static_cast<std::size_t>(code), tables["roles"].size());
  EXPECT_EQ(tables["roles"][code], "partial");
  EXPECT_EQ(tables["roles"].size(), kRoleNames.size());
  ASSERT_EQ(tables["role_meanings"].size(), kRoleNames.size());
  EXPECT_EQ(tables["role_meanings"][code],
            std::string(kRoleMeanings[static_cast<int>(Role::partial)]));
}

TEST(ViewerPage, DataKeepsTheDecisionsAndDecimatesThePath) {
  const render::ReportView report = render::parse_report(small_report("demo"), "demo.json");
  const nlohmann::json data = nlohmann::json::parse(viewer::viewer_data_json(report));
  EXPECT_EQ(data["format"], "multinav-viewer-data/1");
  ASSERT_EQ(data["robots"].size(), 1u);
  EXPECT_EQ(data["robots"][0]["path"].size(), 8u) << "a straight, steady path keeps 2 samples";
  EXPECT_EQ(data["robots"][0]["straight_line_time_s"], 3.5);
  // One array per field; numbers rounded to the table's precision (0.1 degree).
  const nlohmann::json& d = data["decisions"];
  EXPECT_EQ(d["robot"], nlohmann::json({7}));
  EXPECT_EQ(d["critical"], nlohmann::json({nullptr}));
  EXPECT_EQ(d["deviation_deg"], nlohmann::json({1.3}));
  EXPECT_EQ(d["accel"], nlohmann::json({0.5}));
  EXPECT_EQ(d["role"], nlohmann::json({0}));
}

// Issue 23: the page gets the fleet's model and, per robot, its own fields where they differ (as
// the report lists them); the tables name every model field with its parameter's unit.
TEST(ViewerPage, DataCarriesEachRobotsModelWhereItDiffers) {
  nlohmann::json j = small_report("mixed");
  nlohmann::json big = j["robots"][0];
  big["id"] = 8;
  big["radius_m"] = 1.2;
  big["v_max"] = 0.2;
  j["robots"].push_back(big);
  const render::ReportView report = render::parse_report(j, "mixed.json");
  const nlohmann::json data = nlohmann::json::parse(viewer::viewer_data_json(report));
  for (const RobotModelField& f : kRobotModelFields) {
    EXPECT_EQ(data["model"][std::string(f.name)], report.fleet_model.*f.model) << f.name;
  }
  EXPECT_EQ(data["model"]["radius_m"], 0.5);
  EXPECT_EQ(data["robots"][0]["model"], nlohmann::json::object());
  EXPECT_EQ(data["robots"][1]["model"], (nlohmann::json{{"radius_m", 1.2}, {"v_max", 0.2}}));

  const nlohmann::json tables = page_tables(viewer::viewer_html(report));
  ASSERT_EQ(tables["model_fields"].size(), kRobotModelFields.size());
  for (std::size_t i = 0; i < kRobotModelFields.size(); ++i) {
    EXPECT_EQ(tables["model_fields"][i]["name"], kRobotModelFields[i].name);
  }
  EXPECT_EQ(tables["model_fields"][0]["unit"], "m");
  EXPECT_EQ(tables["model_fields"][1]["unit"], "m/s");
}

TEST(ViewerPage, TheDataBlockInflatesToTheDataJson) {
  const render::ReportView report = render::parse_report(small_report("demo"), "demo.json");
  const std::string page = viewer::viewer_html(report);
  const std::string open = "data-encoding=\"deflate-base64\">";
  const std::size_t begin = page.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = page.find("</script>", begin);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(page.substr(begin + open.size(), end - begin - open.size()),
            viewer::compressed_base64(viewer::viewer_data_json(report)));
  // A zlib stream starts with the byte 0x78, whose base64 begins with 'e'.
  EXPECT_EQ(page[begin + open.size()], 'e');
}

TEST(ViewerPage, ASceneNameCannotEndTheDataBlock) {
  const render::ReportView report =
      render::parse_report(small_report("</script><script>alert(1)</script>"), "x.json");
  const std::string page = viewer::viewer_html(report);
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  const std::string data = viewer::viewer_data_json(report);
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(data)["scene"], "</script><script>alert(1)</script>");
}

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = tmp_.path() / "work";
    cap_ = tmp_.path() / "capture";
    fs::create_directories(work_);
    fs::create_directories(cap_);
  }
  ProcessResult view(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{MULTINAV_EXE, "view"};
    argv.insert(argv.end(), args.begin(), args.end());
    ProcessOptions options;
    options.cwd = work_.string();
    return run_process(argv, cap_, options);
  }
  ProcessTempDir tmp_;
  fs::path work_, cap_;
};

TEST_F(ViewCli, WritesOnePage) {
  write_all(work_ / "r.json", small_report("demo").dump());
  const ProcessResult r = view({"r.json", "--out", "run.html"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(read_all(work_ / "run.html").find("multinav-viewer-data/1"), std::string::npos);
}

TEST_F(ViewCli, BadInputExitsTwoNamingTheFileAndWritesNothing) {
  write_all(work_ / "bad.json", "{\"format\": \"multinav-report/1\"");
  write_all(work_ / "wrong.json", "{\"format\": \"something-else/1\"}");
  write_all(work_ / "ok.json", small_report("demo").dump());
  const auto before = snapshot(work_);
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"missing.json", "--out", "a.html"}, "missing.json: cannot open"},
      {{"bad.json", "--out", "a.html"}, "bad.json: invalid JSON"},
      {{"wrong.json", "--out", "a.html"}, "wrong.json: format"},
      {{"ok.json", "--out", "no-such-folder/a.html"}, "no-such-folder"},
      {{"ok.json", "--out", "."}, "."},
  };
  for (const Case& c : cases) {
    const ProcessResult r = view(c.args);
    EXPECT_EQ(r.status, 2) << c.args[0] << " " << c.args[2];
    EXPECT_NE(r.err.find("multinav: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(snapshot(work_), before);
}

TEST_F(ViewCli, RunChecksTheViewerPathBeforeRunning) {
  const auto before = snapshot(work_);
  const ProcessResult r =
      run_process({MULTINAV_EXE, "run", "head-on", "--report", (work_ / "r.json").string(),
                   "--view", (work_ / "no-such-folder" / "v.html").string()},
                  cap_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-folder"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(work_), before);
}

}  // namespace
}  // namespace multinav::test
