// Lack of progress (issue 25): which robots are stuck, since when, where and behind whom, from
// what each interval leaves behind (positions, goal distances, phases, and whom each robot gave
// way to). It only observes: nothing here changes a decision, so a run with it decides exactly
// as before; coordination that resolves gridlock may read it between intervals [ours].
#pragma once

#include <span>
#include <vector>

#include "engine/robot_state.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// When a robot counts as stuck [ours]: it has not arrived, and its straight-line distance to its
/// goal has not fallen at least `progress_m` below the distance it had at its last progress, for
/// `window_s` (docs/coordination.md, "Stuck robots").
struct ProgressRule {
  /// Gain towards the goal that counts as progress [m], in (0, 1e3].
  double progress_m = 0.5;
  /// Time without progress after which a robot is stuck [s], in (0, 1e6].
  double window_s = 30.0;

  /// The rule runs use, derived from the parameters (no parameter of its own): progress_m is the
  /// radius of the fleet's default model, window_s the larger of 30 s and 4 dt_s (the paper's 16 s
  /// intervals give a robot 64 s, four decisions, to get going again).
  static ProgressRule of(const Params& params);
  /// Throws std::invalid_argument naming the field when a value is outside its limits.
  void check() const;
};

/// A robot stuck at the end of a run (RunResult::stuck); robots as indices into the scene.
struct StuckRobot {
  int robot = -1;
  /// Where it was at the last observation [m].
  Vec2 position = Vec2::Zero();
  /// Its last progress (the time it was last at least progress_m closer to its goal than
  /// before; the run's start when never) [s].
  double since_s = 0.0;
  /// The robots it gave way to (or, when it gave way to none, had as its most critical robot)
  /// in the intervals of the last window_s, ascending; empty when none (walled in, circling).
  std::vector<int> behind;
};

/// Fed once per interval; says per robot whether it is stuck, since when and behind whom, and
/// which stuck robots block each other. Robots are indices into the snapshot. Deterministic;
/// the order of robots in a group or a list never depends on threads.
class ProgressMonitor {
 public:
  /// Robots as they start (at `start_s`, usually 0): their reference distances. Throws
  /// std::invalid_argument for a rule outside its limits.
  ProgressMonitor(const Snapshot& start, double start_s, const ProgressRule& rule);

  /// The robots as an interval left them, at `t_s` (later than the last observation), and per
  /// robot the robot that blocked it in that interval (index; -1: none; see blocker_of in
  /// coordination/interval_planner.hpp). `blockers` is empty or has one entry per robot.
  void observe(double t_s, const Snapshot& robots, std::span<const int> blockers);

  const ProgressRule& rule() const { return rule_; }
  /// Time of the last observation [s].
  double time_s() const { return t_s_; }
  int size() const { return static_cast<int>(robots_.size()); }

  /// Not arrived, and no progress for at least window_s.
  bool stuck(int i) const;
  /// Robot i's last progress [s] (StuckRobot::since_s), whether or not it is stuck.
  double since_s(int i) const { return robots_[i].progress_s; }
  /// The robots that blocked robot i in the last window_s (StuckRobot::behind), ascending.
  std::vector<int> behind(int i) const;
  /// Every stuck robot, ascending by index.
  std::vector<StuckRobot> stuck_robots() const;
  /// Groups of mutually blocking stuck robots: each a set of at least two stuck robots of which
  /// every one is behind every other, directly or through others of the group (a strongly
  /// connected component of the `behind` graph among stuck robots). Each group ascending, groups
  /// by their first robot. A stuck robot behind a group but not blocking it is in none.
  std::vector<std::vector<int>> stuck_groups() const;

 private:
  struct Seen {
    int robot;
    double t_s;
  };
  struct Track {
    /// The robot's home, its goal in the start snapshot: a robot stepping aside (step_aside.hpp)
    /// has another goal for a while, and has arrived only when parked at home again.
    Vec2 home = Vec2::Zero();
    bool arrived = false;
    Vec2 position = Vec2::Zero();
    /// Distance to its home at the last progress [m], and when that was [s].
    double reference_m = 0.0;
    double progress_s = 0.0;
    /// Blockers seen since the last progress, each with the last time it was seen.
    std::vector<Seen> blockers;
  };
  ProgressRule rule_;
  double t_s_ = 0.0;
  std::vector<Track> robots_;
};

}  // namespace multinav
