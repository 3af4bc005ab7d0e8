// Experiments, the second part: what a set of job results says per (planner, strategy, preset)
// (success rates, travel-time ratios over scenes) and who wins against whom on travel time.
#pragma once

#include <vector>

#include "coordination/studies/experiment.hpp"

namespace multinav {

/// One row of the many-scene summary: one (planner, strategy, preset).
struct SummaryRow {
  int planner = 0, strategy = 0, preset = 0;
  int scenes = 0;
  double collision_free_rate = 0.0;
  double all_reached_rate = 0.0;
  double robot_contacts_per_scene = 0.0;
  double wall_contacts_per_scene = 0.0;
  /// Mean and median over scenes of T / sum(straight_line_time_s) (scenes with a positive sum).
  double mean_ratio = 0.0, median_ratio = 0.0, max_ratio = 0.0;
  /// Smallest min_clearance_m over the scenes [m] (+inf when no pair ever came within range).
  double min_clearance_m = 0.0;
  /// Mean travel time of a robot [s] (over every robot of every scene).
  double mean_travel_time_s = 0.0;
  /// Violations summed over scenes.
  long long violations = 0;
  long long planner_calls = 0;
  /// The jobs' planning and physics CPU summed [s], and planning CPU per planner call [s].
  double planning_cpu_s = 0.0;
  double physics_cpu_s = 0.0;
  double planning_cpu_per_call_s = 0.0;
};

/// Pairwise wins on T for one (strategy, preset): wins[a][b] = scenes where planner a's total
/// travel time is strictly below planner b's, counted only on scenes where both runs were
/// collision-free and all robots arrived (eligible[a][b] of them).
struct WinMatrix {
  int strategy = 0, preset = 0;
  std::vector<std::vector<int>> wins, eligible;
};

struct ExperimentSummary {
  std::vector<SummaryRow> rows;  ///< planner-major, then strategy, preset
  std::vector<WinMatrix> wins;   ///< strategy-major, then preset
};

ExperimentSummary summarize_experiment(const ExperimentSpec& spec,
                                       const std::vector<JobResult>& results);

}  // namespace multinav
