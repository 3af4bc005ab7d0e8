// The run's summary field table (coordination/result_fields.hpp): the report writes every report
// field with the run's value, derived fields agree with the robots, and the report's docs name
// every field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <variant>

#include "coordination/report.hpp"
#include "coordination/result_fields.hpp"
#include "coordination/run.hpp"
#include "planners/planner.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

struct Ran {
  Scene scene;
  Params params;
  RunResult result;
};

// Straight-line robots on a head-on course collide (Box2D): contacts and a closest approach.
Ran head_on_straight() {
  Ran out{builtin_scene("head-on"), preset_params(Preset::safe), {}};
  const std::unique_ptr<Planner> planner = make_planner("straight", {});
  RunOptions options;
  options.strategy = Strategy::one;
  out.result = run_scene(out.scene, out.params, *planner, options);
  return out;
}

TEST(ResultFields, NamesAreUniqueAndTableRowsLabelled) {
  std::set<std::string> names, job_keys;
  for (const ResultField& f : result_fields()) {
    EXPECT_TRUE(names.insert(std::string(f.name)).second) << f.name;
    if (f.has(kInCompareJob)) {
      EXPECT_TRUE(job_keys.insert(std::string(job_key(f))).second) << f.name;
    }
    if (f.has(kInPaperTable)) {
      EXPECT_FALSE(f.table.md_label.empty()) << f.name;
      EXPECT_FALSE(f.table.csv_label.empty()) << f.name;
    }
  }
  EXPECT_EQ(job_keys.count("intervals"), 1u) << "compare's json keeps its key for intervals_run";
}

TEST(ResultFields, ReportWritesEveryReportFieldWithItsValue) {
  const Ran ran = head_on_straight();
  ASSERT_GT(ran.result.robot_contacts, 0);
  const nlohmann::json report = report_to_json(
      ran.scene, ran.params, {"straight", Strategy::one, Preset::safe, false}, ran.result);
  int report_fields = 0;
  for (const ResultField& f : result_fields()) {
    if (!f.has(kInReport)) {
      EXPECT_FALSE(report.contains(std::string(f.name))) << f.name;
      continue;
    }
    ++report_fields;
    if (!result_written(f, ran.result)) {
      EXPECT_FALSE(report.contains(std::string(f.name))) << f.name << " is written when not empty";
      continue;
    }
    ASSERT_TRUE(report.contains(std::string(f.name))) << f.name;
    EXPECT_EQ(report[std::string(f.name)], result_json(f, ran.result, false)) << f.name;
  }
  EXPECT_GE(report_fields, 14);
  EXPECT_EQ(report["collision_free"], false);
  EXPECT_EQ(report["robot_contacts"], ran.result.robot_contacts);
  EXPECT_TRUE(report["planning_cpu_s"].is_null()) << "no timings asked for";
  const ResultField* cpu = nullptr;
  for (const ResultField& f : result_fields()) cpu = f.name == "planning_cpu_s" ? &f : cpu;
  ASSERT_NE(cpu, nullptr);
  EXPECT_EQ(result_json(*cpu, ran.result, true), ran.result.planning_cpu_s);
}

TEST(ResultFields, ListsAreWrittenOnlyWhenNotEmptyAndAreNoTableRows) {
  RunResult r;
  r.robots.resize(2);
  r.robots[0].id = 7;
  r.robots[1].id = 3;
  const ResultField* stuck = nullptr;
  for (const ResultField& f : result_fields()) {
    if (std::holds_alternative<nlohmann::json>(result_value(f, r))) {
      EXPECT_TRUE(f.has(kOmitWhenEmpty)) << f.name;
      EXPECT_FALSE(f.has(kInPaperTable)) << f.name << ": a list is no table cell";
    }
    if (f.name == "stuck") stuck = &f;
  }
  ASSERT_NE(stuck, nullptr);
  EXPECT_FALSE(result_written(*stuck, r));
  r.stuck.push_back({1, Vec2(2.5, 3.0), 24.0, {0}});
  ASSERT_TRUE(result_written(*stuck, r));
  EXPECT_EQ(result_json(*stuck, r, false),
            nlohmann::json::parse(
                R"([{"id": 3, "position": [2.5, 3.0], "since_s": 24.0, "behind": [7]}])"))
      << "robots by their ids";
}

TEST(ResultFields, DerivedFieldsFollowTheRobots) {
  RunResult r;
  for (const int v : {2, 0, 5}) {
    RobotResult robot;
    robot.violations = v;
    r.robots.push_back(robot);
  }
  EXPECT_EQ(total_violations(r), 7);
  EXPECT_TRUE(std::isnan(travel_time_ratio(r))) << "no straight-line time";
  r.total_travel_time_s = 30.0;
  r.straight_line_time_sum_s = 20.0;
  EXPECT_DOUBLE_EQ(travel_time_ratio(r), 1.5);
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const ResultField& f : result_fields()) {
    if (f.name == "min_clearance_m") {
      EXPECT_TRUE(result_json(f, r, true).is_null());
    }
    if (f.name == "violations") {
      EXPECT_EQ(std::get<int>(result_value(f, r)), 7);
    }
  }
}

TEST(ResultFields, ReportFormatDocNamesEveryReportField) {
  const std::string doc =
      read_text_file(std::string(MULTINAV_SOURCE_DIR) + "/docs/report-format.md", 1 << 20);
  for (const ResultField& f : result_fields()) {
    if (f.has(kInReport)) {
      EXPECT_NE(doc.find("`" + std::string(f.name) + "`"), std::string::npos) << f.name;
    }
  }
}

}  // namespace
}  // namespace multinav
