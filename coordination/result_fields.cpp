#include "coordination/result_fields.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

namespace multinav {
namespace {

ResultValue violations_value(const RunResult& r) {
  return total_violations(r);
}

ResultValue ratio_value(const RunResult& r) {
  return travel_time_ratio(r);
}

ResultValue stuck_value(const RunResult& r) {
  return stuck_json(r);
}

constexpr std::uint8_t kEverywhere = kInReport | kInCompareJob | kInPaperTable;
constexpr std::uint8_t kReportAndJobs = kInReport | kInCompareJob;

// The names are those the outputs have always had: compare's json calls intervals_run
// "intervals", and its tables say "all arrived" for all_reached (docs/report-format.md).
constexpr std::array<ResultField, 16> kResultFields{{
    {"collision_free", &RunResult::collision_free, kReportAndJobs},
    {"total_travel_time_s",
     &RunResult::total_travel_time_s,
     kEverywhere,
     {"total T [s]", "total_T_s", 2}},
    {"T_over_straight", &ratio_value, kInPaperTable, {"T / T_line", "T_over_straight", 3}},
    {"all_reached", &RunResult::all_reached, kEverywhere, {"all arrived", "all_arrived"}},
    {"robot_contacts",
     &RunResult::robot_contacts,
     kEverywhere,
     {"contacts robot-robot", "robot_contacts"}},
    {"wall_contacts", &RunResult::wall_contacts, kEverywhere, {"contacts wall", "wall_contacts"}},
    {"violations", &violations_value, kEverywhere, {"violations", "violations"}},
    {"planner_calls", &RunResult::planner_calls, kEverywhere, {"planner calls", "planner_calls"}},
    {"planning_cpu_s",
     &RunResult::planning_cpu_s,
     kEverywhere | kTiming,
     {"planning CPU per run [ms]", "planning_cpu_ms", 3, 1e3}},
    {"physics_cpu_s",
     &RunResult::physics_cpu_s,
     kEverywhere | kTiming,
     {"physics CPU per run [ms]", "physics_cpu_ms", 3, 1e3}},
    {"straight_line_time_sum_s", &RunResult::straight_line_time_sum_s, kReportAndJobs},
    {"min_clearance_m", &RunResult::min_clearance_m, kReportAndJobs | kFiniteOrNull},
    {"max_tracking_error_m", &RunResult::max_tracking_error_m},
    {"end_time_s", &RunResult::end_time_s},
    {"intervals_run", &RunResult::intervals_run, kReportAndJobs, {}, "intervals"},
    {"stuck", &stuck_value, kInReport | kOmitWhenEmpty},
}};

}  // namespace

std::span<const ResultField> result_fields() {
  return kResultFields;
}

ResultValue result_value(const ResultField& field, const RunResult& result) {
  return std::visit(
      [&](const auto& get) -> ResultValue {
        if constexpr (std::is_member_object_pointer_v<std::decay_t<decltype(get)>>) {
          return result.*get;
        } else {
          return get(result);
        }
      },
      field.value);
}

nlohmann::json result_json(const ResultField& field, const RunResult& result, bool timings) {
  if (field.has(kTiming) && !timings) return nullptr;
  const ResultValue value = result_value(field, result);
  if (field.has(kFiniteOrNull) && !std::isfinite(std::get<double>(value))) return nullptr;
  return std::visit([](auto v) { return nlohmann::json(v); }, value);
}

bool result_written(const ResultField& field, const RunResult& result) {
  if (!field.has(kOmitWhenEmpty)) return true;
  const ResultValue value = result_value(field, result);
  const nlohmann::json* list = std::get_if<nlohmann::json>(&value);
  return list == nullptr || !list->empty();
}

int total_violations(const RunResult& result) {
  int violations = 0;
  for (const RobotResult& r : result.robots) violations += r.violations;
  return violations;
}

double travel_time_ratio(const RunResult& result) {
  return result.straight_line_time_sum_s > 0.0
             ? result.total_travel_time_s / result.straight_line_time_sum_s
             : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace multinav

namespace multinav {

nlohmann::json stuck_json(const RunResult& result) {
  nlohmann::json out = nlohmann::json::array();
  const auto id_of = [&](int index) { return result.robots[index].id; };
  for (const StuckRobot& s : result.stuck) {
    nlohmann::json behind = nlohmann::json::array();
    for (const int b : s.behind) behind.push_back(id_of(b));
    out.push_back(
        {{"id", id_of(s.robot)},
         // Rounded as the report's path samples are (0.1 mm).
         {"position",
          {std::round(s.position.x() * 1e4) / 1e4, std::round(s.position.y() * 1e4) / 1e4}},
         {"since_s", s.since_s},
         {"behind", std::move(behind)}});
  }
  return out;
}

}  // namespace multinav
