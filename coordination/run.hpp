// The run loop: plan every interval, execute it (Box2D or the analytic model), track arrivals,
// travel times, contacts and decisions until every robot is parked or the time limit.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "coordination/interval_planner.hpp"
#include "coordination/progress.hpp"
#include "engine/world.hpp"
#include "scenes/scene.hpp"

namespace multinav {

struct RunOptions {
  Strategy strategy = Strategy::two;
  /// Box2D verification (true) or the planner-level analytic model (false, used by training).
  bool box2d = true;
  /// Spacing of recorded path samples [s], in (0, 0.5]; 0 records no paths.
  double path_every_s = 0.25;
  /// The largest path_every_s the tools accept [s]: the plots and the viewer need at least two
  /// samples a second to draw smooth paths.
  static constexpr double kMaxPathEveryS = 0.5;
  /// Record every decision (reports, frames); training turns it off.
  bool record_decisions = true;
  /// Optional observer of every planner call.
  PlanObserver observer;
  /// Threads of the run's pool, the calling thread included (0: all cores): planning runs on all
  /// of them, and with Box2D two of them share the sub-steps (one steps, one computes the plans'
  /// targets ahead). The result does not depend on it; planning_cpu_s and physics_cpu_s count
  /// every thread's CPU.
  int threads = 1;
  /// Optional stop request (a signal), polled before every interval: when it returns true the run
  /// ends there with RunResult::stopped set (its outcome is then incomplete, not a verdict).
  std::function<bool()> stop;
};

/// One path sample.
struct PathSample {
  double t, x, y, heading_deg;
};

struct RobotResult {
  int id = 0;
  /// The robot's own body and limits (scenes/robot_model.hpp).
  RobotModel model;
  bool reached = false;
  /// T_i = U_i dT + T_rem_i [s]; the time limit when not reached.
  double travel_time_s = 0.0;
  double straight_line_time_s = 0.0;
  /// U_i: complete intervals before arrival.
  int intervals = 0;
  double t_rem_s = 0.0;
  int violations = 0;
  std::vector<PathSample> path;
};

struct RunResult {
  std::vector<RobotResult> robots;
  /// Contacts, robots as indices into the scene's robots (b = ContactEvent::kWall for walls).
  std::vector<ContactEvent> contacts;
  std::vector<Decision> decisions;  ///< robot/critical as robot indices
  int robot_contacts = 0;
  int wall_contacts = 0;
  bool collision_free = true;
  bool all_reached = false;
  /// Paper eq. 1: sum of travel times [s].
  double total_travel_time_s = 0.0;
  double straight_line_time_sum_s = 0.0;
  double min_clearance_m = 0.0;
  /// Largest distance between a robot's Box2D body and its plan after a sub-step [m] (0 for the
  /// analytic executor): what path_clearance_m must allow beyond 2 radius_m.
  double max_tracking_error_m = 0.0;
  /// Where and when that was (robot indices).
  ClosestPair closest;
  double end_time_s = 0.0;
  int intervals_run = 0;
  int planner_calls = 0;
  double planning_cpu_s = 0.0;
  double physics_cpu_s = 0.0;
  /// Threads of the run's pool used (RunOptions::threads).
  int threads = 1;
  /// RunOptions::stop asked the run to end early.
  bool stopped = false;
  /// The robots stuck when the run ended (coordination/progress.hpp, ProgressRule::of(params)),
  /// ascending; empty when none (every robot that did not arrive was still getting closer).
  std::vector<StuckRobot> stuck;
};

/// Runs a validated scene with the parameters in force. Deterministic.
RunResult run_scene(const Scene& scene, const Params& params, const Planner& planner,
                    const RunOptions& options);

}  // namespace multinav
