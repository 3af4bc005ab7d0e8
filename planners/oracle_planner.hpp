// Planner `oracle` (SPEC 5): the teacher of the network's imitation fitness. A grid search over
// deviations (1 deg steps in [-theta_max, theta_max]) and accelerations (10 values in
// [a_min, a_max]) for the action that keeps d_cpa >= d_min to the most critical robot over the
// look-ahead and leaves the smallest time-to-goal bound. It is also a fine planner on its own.
#pragma once

#include "engine/robot_state.hpp"
#include "planners/planner.hpp"

namespace multinav {

struct OracleOptions {
  /// The arena. When known (both sides > 0), an action whose interval takes the robot's disk
  /// outside the arena is a violation and never chosen while another exists (the disk itself,
  /// with no gap). Unknown: walls are ignored (the registered `oracle` planner ignores them;
  /// training, which knows each scene's arena, sets it).
  Arena arena;
  // The grid (oracle_deviation_step_deg, oracle_accel_steps) is in Params, declared with the other
  // parameters so that a scene or --param can set it.
};

/// The oracle's choice and why.
struct OracleResult {
  PlanCommand command;
  /// Whether the chosen action keeps the clearance (else it is the best available fallback).
  bool feasible = false;
  /// Smallest centre distance to the critical robot over the look-ahead [m], at check steps.
  double clearance_m = 0.0;
  /// Time-to-goal bound of the chosen action: dT + straight_line_time from the interval's end [s].
  double time_bound_s = 0.0;
};

/// The oracle's decision for robot `self` against `other` (the most critical robot).
///
/// Model: self follows make_segment(self, goal line + deviation, accel, max(horizon, dT)); other
/// keeps its velocity (RobotView::velocity, zero when parked). An action is feasible when the
/// centre distance at every check step (params.check_step_s) of [0, horizon] is at least
/// min(d_min, current distance) (already closer than d_min: it must not close in further), it
/// does not violate a constraint (a turn beyond omega_max dT when on_violation is stop; leaving the
/// arena in the interval when the arena is known). Among feasible actions the smallest bound
/// dT + straight_line_time(|goal - p(dT)|, v(dT)) wins. Without a feasible action: the largest
/// clearance among non-violating ones (among all, if every one violates). Ties, in order: smaller
/// |deviation|, clockwise (negative) deviation first, larger acceleration. Deterministic.
OracleResult oracle_decision(const RobotView& self, const RobotView& other, const Params& params,
                             const OracleOptions& options = {});

class OraclePlanner : public Planner {
 public:
  explicit OraclePlanner(const OracleOptions& options = {}) : options_(options) {}
  std::string_view name() const override { return "oracle"; }
  PlanCommand plan(const PlanRequest& request) const override;

 private:
  OracleOptions options_;
};

}  // namespace multinav
