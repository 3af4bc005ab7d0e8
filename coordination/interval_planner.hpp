// One interval of decisions for every robot (SPEC sections 3, 4, 7), two-phase: every robot decides
// from the same frozen snapshot, then all plans are committed together, so the order of robots
// never changes the result.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "coordination/partial_coordination.hpp"
#include "coordination/report_format.hpp"
#include "engine/critical.hpp"
#include "engine/trajectory.hpp"
#include "planners/planner.hpp"

namespace multinav {

class ThreadPool;

/// Role (a robot's role in one decision) lives in report_format.hpp, which reports share.
std::string_view role_name(Role role);

/// One recorded decision: who, against whom, with what inputs and outputs, in which round.
struct Decision {
  int interval = 0;
  /// 0: the strategy decision; k > 0: re-pick in decision round k.
  int round = 0;
  /// Robot index (into the scene's robots) and its most critical robot's index (or -1).
  int robot = -1;
  int critical = -1;
  double distance_m = 0.0;
  double angle_rad = 0.0;
  /// Final heading relative to the goal line [rad] and acceleration [m/s^2].
  double deviation_rad = 0.0;
  double accel = 0.0;
  Role role = Role::free;
};

/// Called for every planner call, with the request and the planner's raw answer (for training
/// data and studies). May be empty.
using PlanObserver = std::function<void(const PlanRequest&, const PlanCommand&)>;

/// What a robot does in the interval.
struct RobotPlan {
  /// Motion from the interval's start; covers at least the look-ahead (approach plans end at the
  /// goal and hold there).
  Trajectory path;
  /// True when `path` ends on the goal at rest (final approach): the robot is committed to it.
  bool approach = false;
  /// Constraint violations counted in this interval (0 or 1).
  int violations = 0;
  /// The choice, for the next interval's hysteresis (scored coordination).
  PreviousChoice choice;
  /// Whom the robot met in this interval's decisions (robot indices, -1: none), recorded for the
  /// progress monitor (coordination/progress.hpp); they change no decision. `critical`: its most
  /// critical robot (phase 1); `gave_way_to`: the robot it gave way to last (the one it yielded
  /// to by its role, re-picked against in a decision round, or braked or re-picked for in the
  /// last line of defence).
  int critical = -1;
  int gave_way_to = -1;
};

/// The robot that blocked a robot in an interval: the one it gave way to, else its most critical
/// robot (-1: neither).
inline int blocker_of(const RobotPlan& plan) {
  return plan.gave_way_to >= 0 ? plan.gave_way_to : plan.critical;
}

/// Per-robot memory the run keeps between intervals.
struct RobotMemory {
  /// The committed final-approach trajectory, as seen from this interval's start (valid when the
  /// snapshot's phase is approach).
  Trajectory approach;
  /// What the robot chose in the previous interval.
  PreviousChoice previous;
};

struct IntervalContext {
  const Params& params;
  const Planner& planner;
  Strategy strategy = Strategy::two;
  int interval = 0;
  Arena arena;
  PlanObserver observer;  ///< optional
  /// Plans the robots of each phase on this pool (optional: null plans on the calling thread).
  /// The result does not depend on it.
  ThreadPool* pool = nullptr;
};

/// plan_interval's per-robot buffers, kept by whoever plans interval after interval (the run) so
/// that each interval reuses their capacity: at 10,000 robots they are megabytes, and fresh ones
/// were faulted in and handed back to the OS on every call (twice the planning time). Serves one
/// plan_interval call at a time; what it holds never changes a result.
class IntervalWorkspace {
 public:
  IntervalWorkspace();
  ~IntervalWorkspace();
  IntervalWorkspace(IntervalWorkspace&&) noexcept;
  IntervalWorkspace& operator=(IntervalWorkspace&&) noexcept;

  struct Buffers;  ///< defined with the phases that fill them

 private:
  friend std::span<const RobotPlan> plan_interval(const IntervalContext&, const Snapshot&,
                                                  std::span<const RobotMemory>,
                                                  std::vector<Decision>*, IntervalWorkspace&);
  friend std::vector<RobotPlan> plan_interval(const IntervalContext&, const Snapshot&,
                                              std::span<const RobotMemory>, std::vector<Decision>*);
  std::unique_ptr<Buffers> buffers_;
};

/// Plans one interval. `memory[i]` holds robot i's committed approach when its phase is approach.
/// Appends decisions to `decisions` (when non-null). Deterministic; independent of robot order.
/// The plans live in `workspace` until its next use.
std::span<const RobotPlan> plan_interval(const IntervalContext& context, const Snapshot& robots,
                                         std::span<const RobotMemory> memory,
                                         std::vector<Decision>* decisions,
                                         IntervalWorkspace& workspace);

/// The same with a workspace of its own, for a single interval.
std::vector<RobotPlan> plan_interval(const IntervalContext& context, const Snapshot& robots,
                                     std::span<const RobotMemory> memory,
                                     std::vector<Decision>* decisions);

}  // namespace multinav
