// Segment kinematics (SPEC section 2): a robot's motion over an interval is a chain of pieces, each
// with a constant turn rate and a constant acceleration, integrated in closed form. The same model
// drives Box2D (as the tracked reference), the planner-level simulation used in training, and the
// path checks of coordination, so all three agree on where a plan goes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "engine/robot_state.hpp"
#include "scenes/arena.hpp"
#include "scenes/params.hpp"
#include "scenes/robot_model.hpp"

namespace multinav {

/// One piece of motion: constant turn rate and acceleration for a duration.
struct MotionPiece {
  /// Duration [s], >= 0.
  double duration_s = 0.0;
  /// Turn rate [rad/s], + counter-clockwise.
  double omega_rad_s = 0.0;
  /// Acceleration along the heading [m/s^2]; the piece never takes the speed below 0.
  double accel = 0.0;
};

class Trajectory {
 public:
  static constexpr int kMaxPieces = 8;

  Trajectory() = default;
  /// A trajectory that holds `start` (no pieces) until pieces are appended.
  explicit Trajectory(const RobotState& start) { knots_[0] = Knot::at(start); }

  /// Appends a piece; pieces of zero duration are dropped. At most kMaxPieces.
  void append(const MotionPiece& piece);
  /// Appends motion at constant turn rate with acceleration `accel` for `duration_s`, split where
  /// the speed reaches `v_cap` (accelerating) or 0 (braking), after which the speed stays there.
  void append_capped(double duration_s, double omega_rad_s, double accel, double v_cap);

  /// State at local time t (clamped to [0, duration()]); after the last piece the robot holds its
  /// final position, heading and speed 0 if the last piece ended at rest, else its final speed.
  RobotState state_at(double t) const;
  const RobotState& start() const { return knots_[0].s; }
  RobotState end() const { return state_at(duration()); }
  double duration() const { return duration_; }
  int piece_count() const { return count_; }
  const MotionPiece& piece(int k) const { return pieces_[k]; }
  /// The largest speed along the whole path [m/s]: a piece's speed is monotone, so a knot's.
  double max_speed() const {
    double v = knots_[0].s.v;
    for (int k = 1; k <= count_; ++k) v = std::max(v, knots_[k].s.v);
    return v;
  }

  /// The same motion seen from local time t0 on: starts at state_at(t0).
  Trajectory suffix(double t0) const;
  /// The motion up to local time t1 only (then holding, as after any last piece).
  Trajectory truncated(double t1) const;
  /// Appends every piece of `next` (which should start where this one ends).
  void append_all(const Trajectory& next);

 private:
  // The state where each piece begins, with the cosine and sine of its heading, computed once when
  // the piece is appended: state_at() is called for every robot at every sub-step and path sample,
  // and walking the pieces from the start with a sincos per piece was the largest cost of big
  // runs. The knots are exactly the states the walk would compute (same operations, same order),
  // so results are bit-identical to evaluating from the start.
  struct Knot {
    RobotState s;
    double cos_h = 1.0, sin_h = 0.0;
    static Knot at(const RobotState& state) {
      return {state, std::cos(state.heading), std::sin(state.heading)};
    }
  };
  /// knots_[k]: state at the start of piece k; knots_[count_]: the end state.
  std::array<Knot, kMaxPieces + 1> knots_{};
  std::array<MotionPiece, kMaxPieces> pieces_{};
  /// Sum of the pieces' durations, accumulated in piece order.
  double duration_ = 0.0;
  int count_ = 0;
};

/// Integrates one piece from `s` for time `t` (0 <= t <= piece.duration_s) in closed form.
RobotState advance(const RobotState& s, const MotionPiece& piece, double t);

// Every motion below is the robot's own: its model gives v_max, a_max, b_max and radius_m; the
// parameters give what belongs to the algorithm (omega_max, profiles, check steps).

/// The normal segment (SPEC 2): an arc turning at up to omega_max from the current heading to
/// `target_heading`, then a straight line; speed v0 + a t capped at the robot's v_max; lasting
/// `duration_s`.
/// A robot at rest (v0 = 0) turns in place first: all the way (rest_turn in_place), or until the
/// target is within 90 deg (arc) [ours].
/// The turn is not limited here: callers decide what a too-large turn means (a violation).
Trajectory make_segment(const RobotState& s, double target_heading, double accel, double duration_s,
                        const RobotModel& model, const Params& params);

/// Like make_segment, but with the speed changing towards `target_speed` at rate `speed_rate`
/// (> 0) and then held there (used for half-speed and stopping alternatives).
Trajectory make_segment_to_speed(const RobotState& s, double target_heading, double target_speed,
                                 double speed_rate, double duration_s, const Params& params);

/// Brakes at b_max to rest and holds, turning in place towards `target_heading` once stopped.
Trajectory make_stop(const RobotState& s, double target_heading, double duration_s,
                     const RobotModel& model, const Params& params);

/// Final approach (SPEC 2): turn to the goal and stop on it. `uniform` (paper): brake uniformly
/// (T = 2 d / v); a robot slower than approach_min_speed instead accelerates at a_max (capped at
/// v_max) and brakes at b_max, which is the from-rest rule of SPEC extended to slow robots [ours].
/// `fastest` (safe): always that time-optimal profile [ours]. The trajectory ends exactly on
/// `goal` at rest; its duration is the time to arrive.
Trajectory make_approach(const RobotState& s, const Vec2& goal, const RobotModel& model,
                         const Params& params);

/// Fastest time from rest-or-`v0` to stop on a goal `distance` away along a straight line under the
/// robot's limits (accelerate at a_max to v_max, brake at b_max): the straight-line lower bound.
double straight_line_time(double distance, double v0, const RobotModel& model);

/// Whether the interval part [0, dT] of `path` takes the disk (radius_m + gap_m) further out of
/// the arena than it starts, sampled at dT k / check_steps(dT), k = 1..: the wall rule of plans
/// (Arena::kPlanGapM says which caller keeps which gap).
bool leaves_arena(const Trajectory& path, const RobotModel& model, const Params& params,
                  const Arena& arena, double gap_m);

/// Whether the final approach starts: `uniform`: d_goal <= max(d_min, v^2 / (2 b_max)) (SPEC 2);
/// `fastest`: d_goal <= max(v^2 / (2 b_max) + v check_step_s, 2 radius_m) [ours].
bool in_approach_range(double goal_distance, double speed, const RobotModel& model,
                       const Params& params);

}  // namespace multinav
