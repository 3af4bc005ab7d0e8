#include "coordination/studies/experiment_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coordination/result_fields.hpp"

namespace multinav {
namespace {

const RunResult& run_of(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                        const ExperimentJob& job) {
  return results[job_index(spec, job)].run;
}

SummaryRow summary_row(const ExperimentSpec& spec, const std::vector<JobResult>& results, int p,
                       int g, int r) {
  const int ns = static_cast<int>(spec.scenes.size());
  SummaryRow row;
  row.planner = p;
  row.strategy = g;
  row.preset = r;
  row.scenes = ns;
  std::vector<double> ratios;
  double travel_sum = 0.0;
  long long robots = 0;
  int free = 0, arrived = 0;
  long long robot_contacts = 0, wall_contacts = 0;
  row.min_clearance_m = std::numeric_limits<double>::infinity();
  for (int s = 0; s < ns; ++s) {
    const RunResult& j = run_of(spec, results, {s, p, g, r});
    row.min_clearance_m = std::min(row.min_clearance_m, j.min_clearance_m);
    free += j.collision_free ? 1 : 0;
    arrived += j.all_reached ? 1 : 0;
    robot_contacts += j.robot_contacts;
    wall_contacts += j.wall_contacts;
    row.violations += total_violations(j);
    row.planner_calls += j.planner_calls;
    row.planning_cpu_s += j.planning_cpu_s;
    row.physics_cpu_s += j.physics_cpu_s;
    const double ratio = travel_time_ratio(j);
    if (std::isfinite(ratio)) ratios.push_back(ratio);
    for (const RobotResult& robot : j.robots) travel_sum += robot.travel_time_s;
    robots += static_cast<long long>(j.robots.size());
  }
  row.collision_free_rate = static_cast<double>(free) / ns;
  row.all_reached_rate = static_cast<double>(arrived) / ns;
  row.robot_contacts_per_scene = static_cast<double>(robot_contacts) / ns;
  row.wall_contacts_per_scene = static_cast<double>(wall_contacts) / ns;
  row.mean_travel_time_s = robots > 0 ? travel_sum / static_cast<double>(robots) : 0.0;
  if (!ratios.empty()) {
    double sum = 0.0;
    for (double x : ratios) sum += x;
    row.mean_ratio = sum / static_cast<double>(ratios.size());
    std::sort(ratios.begin(), ratios.end());
    const std::size_t m = ratios.size() / 2;
    row.median_ratio = ratios.size() % 2 ? ratios[m] : 0.5 * (ratios[m - 1] + ratios[m]);
    row.max_ratio = ratios.back();
  }
  row.planning_cpu_per_call_s =
      row.planner_calls > 0 ? row.planning_cpu_s / static_cast<double>(row.planner_calls) : 0.0;
  return row;
}

WinMatrix win_matrix(const ExperimentSpec& spec, const std::vector<JobResult>& results, int g,
                     int r) {
  const int np = static_cast<int>(spec.planners.size());
  WinMatrix w;
  w.strategy = g;
  w.preset = r;
  w.wins.assign(np, std::vector<int>(np, 0));
  w.eligible.assign(np, std::vector<int>(np, 0));
  for (int s = 0; s < static_cast<int>(spec.scenes.size()); ++s) {
    for (int a = 0; a < np; ++a) {
      const RunResult& ja = run_of(spec, results, {s, a, g, r});
      if (!ja.collision_free || !ja.all_reached) continue;
      for (int b = 0; b < np; ++b) {
        const RunResult& jb = run_of(spec, results, {s, b, g, r});
        if (a == b || !jb.collision_free || !jb.all_reached) continue;
        ++w.eligible[a][b];
        if (ja.total_travel_time_s < jb.total_travel_time_s) ++w.wins[a][b];
      }
    }
  }
  return w;
}

}  // namespace

ExperimentSummary summarize_experiment(const ExperimentSpec& spec,
                                       const std::vector<JobResult>& results) {
  if (results.size() != job_count(spec)) {
    throw std::invalid_argument("summarize_experiment: results do not match the spec");
  }
  const int np = static_cast<int>(spec.planners.size());
  const int ng = static_cast<int>(spec.strategies.size());
  const int nr = static_cast<int>(spec.presets.size());
  ExperimentSummary out;
  for (int p = 0; p < np; ++p) {
    for (int g = 0; g < ng; ++g) {
      for (int r = 0; r < nr; ++r) out.rows.push_back(summary_row(spec, results, p, g, r));
    }
  }
  for (int g = 0; g < ng; ++g) {
    for (int r = 0; r < nr; ++r) out.wins.push_back(win_matrix(spec, results, g, r));
  }
  return out;
}

}  // namespace multinav
