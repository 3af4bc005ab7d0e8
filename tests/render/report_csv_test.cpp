// The CSV tables of a report (render/report_csv.hpp): speeds from positions, rows from the
// report's samples, decisions and contacts, and the docs' column lists equal to the tables.
#include "render/report_csv.hpp"

#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/generated_docs.hpp"

namespace multinav::render {
namespace {

using nlohmann::json;

/// A report of one robot that accelerates from rest along x (x = t^2 / 2 over samples 0.5 s
/// apart), a decision without planner inputs, and a wall contact.
json accelerating_robot_report() {
  json path = json::array();
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.5 * k;
    path.push_back({t, 1.0 + t * t / 2, 3.0, 0.0});
  }
  return {
      {"format", "multinav-report/1"},
      {"scene", "test"},
      {"arena", {10.0, 10.0}},
      {"planner", "pfm"},
      {"strategy", 2},
      {"preset", "safe"},
      {"params", {{"dt_s", 2.0}, {"d_min_m", 3.2}, {"radius_m", 0.5}}},
      {"collision_free", false},
      {"all_reached", false},
      {"total_travel_time_s", 2.0},
      {"min_clearance_m", nullptr},
      {"end_time_s", 2.0},
      {"robots",
       {{{"id", 7},
         {"start", {1.0, 3.0}},
         {"goal", {9.0, 3.0}},
         {"reached", false},
         {"travel_time_s", nullptr},
         {"path", path}}}},
      {"contacts", {{{"t", 1.25}, {"a", 7}, {"b", "wall"}, {"point", {1.5, 2.5}}}}},
      {"decisions",
       {{{"interval", 0}, {"round", 1}, {"robot", 7}, {"critical", nullptr}, {"role", "free"}}}}};
}

TEST(ReportCsv, SpeedsAreCentralDifferencesOneSidedAtTheEnds) {
  const ReportView report = parse_report(accelerating_robot_report(), "r.json");
  const std::vector<double> v = path_speeds_m_s(report.robots[0]);
  ASSERT_EQ(v.size(), 5u);
  // x = t^2 / 2: a central difference is exact for a parabola (v = t) inside; the one-sided ends
  // are the mean speed over the first / last 0.5 s.
  EXPECT_DOUBLE_EQ(v[0], 0.25);
  EXPECT_DOUBLE_EQ(v[1], 0.5);
  EXPECT_DOUBLE_EQ(v[2], 1.0);
  EXPECT_DOUBLE_EQ(v[3], 1.5);
  EXPECT_DOUBLE_EQ(v[4], 1.75);
}

TEST(ReportCsv, RowsFollowTheReport) {
  const ReportView report = parse_report(accelerating_robot_report(), "r.json");
  EXPECT_EQ(paths_csv(report),
            "robot,t_s,x_m,y_m,heading_deg,speed_m_s\n"
            "7,0,1,3,0,0.25\n"
            "7,0.5,1.125,3,0,0.5\n"
            "7,1,1.5,3,0,1\n"
            "7,1.5,2.125,3,0,1.5\n"
            "7,2,3,3,0,1.75\n");
  EXPECT_EQ(decisions_csv(report),
            "interval,round,robot,critical,role,distance_m,angle_deg,deviation_deg,accel\n"
            "0,1,7,,free,,,,\n");
  EXPECT_EQ(contacts_csv(report), "t_s,a,b,x_m,y_m\n1.25,7,wall,1.5,2.5\n");
}

TEST(ReportCsv, OneSampleStandsStill) {
  json j = accelerating_robot_report();
  j["robots"][0]["path"] = json::array({{0.0, 2.0, 2.0, 90.0}});
  const ReportView report = parse_report(j, "r.json");
  EXPECT_EQ(path_speeds_m_s(report.robots[0]), std::vector<double>{0.0});
}

// Set MULTINAV_UPDATE_GENERATED_FILES=1 to rewrite the section after changing a column table.
TEST(ReportCsv, ReportFormatDocumentListsTheColumns) {
  test::expect_generated_section("docs/report-format.md", "csv-columns", markdown_csv_columns());
}

}  // namespace
}  // namespace multinav::render
