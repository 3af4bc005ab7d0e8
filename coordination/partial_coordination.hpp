// The motion rules coordination applies to a (heading, acceleration) choice: the constraint checks
// and their remedies (SPEC 4), the sampled path book used for clearance checks over the look-ahead,
// and the two kinds of partial coordination (SPEC 7): tangent and sampled.
#pragma once

#include <span>
#include <vector>

#include "engine/robot_state.hpp"
#include "engine/trajectory.hpp"
#include "scenes/arena.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// A path with the outcome of its constraint checks.
struct CheckedPath {
  Trajectory path;
  /// The final target heading [rad] (after saturation or clipping).
  double heading = 0.0;
  double accel = 0.0;
  int violations = 0;
};

/// How long a plan runs [s]: the look-ahead, or the interval when that is longer (a robot must
/// not stand still for the part of a long interval beyond the look-ahead).
double plan_length_s(const Params& params);

/// Builds the path for heading `heading` and acceleration `accel` over the look-ahead, applying the
/// constraint rules: a turn beyond omega_max dT or a path leaving the arena is a violation; in the
/// `stop` mode (paper) the robot stops for the interval; in `turn_in_place` (safe) the turn
/// saturates, a heading that would leave the arena is clipped to the nearest one that does not,
/// and a robot that still cannot move turns in place towards its goal.
CheckedPath checked_segment(const RobotView& robot, double heading, double accel,
                            const Params& params, const Arena& arena);

/// Every robot's path sampled at t = 0, c, 2c, ... up to the look-ahead (c = check_step_s).
class PathBook {
 public:
  void reset(int robots, const Params& params);
  void set(int i, const Trajectory& path);
  std::span<const Vec2> samples(int i) const {
    return std::span<const Vec2>(points_).subspan(static_cast<std::size_t>(i) * count_, count_);
  }
  int count() const { return count_; }
  double step() const { return step_; }
  /// Every sample index once, coarse to fine: the look-ahead's end, then midpoints of ever finer
  /// halves, the start last. An unsafe candidate usually fails within the first few.
  std::span<const int> coarse_to_fine() const { return order_; }

 private:
  std::vector<Vec2> points_;
  std::vector<int> order_;
  int count_ = 0;
  double step_ = 0.0;
};

/// Clearance robot i needs from robot j along the look-ahead. `sampled`/`tangent`: pair_clearance
/// (engine/critical.hpp); `scored`: path_clearance_m for every pair, but only squeeze_clearance_m
/// from a parked robot (it does not move) and never more than it is from i's goal (goals may be
/// 2 r apart). Never more than they
/// are apart now (a robot already inside the distance must not get closer, but is not asked to
/// jump out) [ours].
double required_clearance(const RobotView& self, const RobotView& other, const Params& params);

/// Smallest ratio (distance / required clearance) between path samples `mine` and robot j's
/// samples over the look-ahead; >= 1 means the paths keep their distance.
double clearance_ratio(std::span<const Vec2> mine, std::span<const Vec2> theirs, double required);

/// Tangent partial coordination (paper preset): the heading along the tangent, in the other's
/// moving frame, to the d_min circle around `other`, the tangent nearer the goal line; straight
/// away when already inside d_min. `other_velocity` is the other's chosen velocity [m/s].
double tangent_heading(const RobotView& self, double accel, const RobotView& other,
                       const Vec2& other_velocity, const Params& params);

/// Result of sampled partial coordination.
struct SampledChoice {
  CheckedPath path;
  /// Whether some candidate kept every clearance (else: the largest-clearance fallback).
  bool clear = false;
  /// Scored: whether the planner's own command was kept (no correction was needed).
  bool own = false;
  /// Scored: whether the choice is the final approach (ends on the goal at rest).
  bool approach = false;
};

/// Sampled partial coordination (safe preset): on a sample_step grid within +-theta_max of the goal
/// line, nearest the goal line first (clockwise first on ties: keep right), the first heading whose
/// path keeps the required clearance from every neighbour's path in `book`; then the same at half
/// speed; then squeezing past parked robots at squeeze_clearance_m [ours]; then stopping; else
/// the candidate with the largest clearance.
SampledChoice sampled_heading(const std::vector<RobotView>& robots, int self, double accel,
                              std::span<const int> neighbors, const PathBook& book,
                              const Params& params, const Arena& arena);

/// Predicted arrival time [s from the interval's start] of `robot` following `path`: the
/// earliest, over four times t spread over the look-ahead, of t plus the straight-line time of the
/// distance still to go from the state at t (to its aim and on along its route) plus the turn it
/// still needs towards the aim at omega_max [ours].
double predicted_arrival_s(const Trajectory& path, const RobotView& robot, const Params& params);

/// What a robot chose in the previous interval, for hysteresis in scored coordination.
struct PreviousChoice {
  /// Whether the previous interval's motion was chosen by coordination.
  bool coordinated = false;
  /// Its heading [rad] and deviation from the goal line then [rad].
  double heading = 0.0;
  double deviation_rad = 0.0;
};

/// Scored partial coordination (safe preset) [ours]: candidate motions are `own` (the planner's
/// command, always first: it is kept whenever it is safe), the previous heading (with
/// escapes_compete, only among the escapes when it lies beyond theta_max), every heading on a
/// sample_step grid within +-theta_max of the goal line that the interval's turn allows, each at
/// the planner's acceleration, holding speed and slowing to half speed at b_max, and, for a robot
/// at rest, turning in place all the way before driving off; stopping, and the final approach when
/// in range; then, if none of these is safe, headings beyond theta_max (backing out of a jam), at
/// the planner's acceleration and at half speed. Slower motions of a heading are made only once its
/// faster one proved unsafe. Safe: keeps required_clearance from every neighbour's path in `book`
/// and stays in the arena over the whole look-ahead. Of the safe ones, the one with the
/// earliest predicted arrival wins, where changing sides from the previous choice costs
/// hysteresis_s and passing on the left keep_right_s. Nothing safe: the candidate with the largest
/// clearance (clear = false).
/// `own_samples`: own.path's positions at the book's times when the caller has them (robot
/// self's row of `book` when that holds own.path), else empty; the choice is the same.
SampledChoice scored_motion(const std::vector<RobotView>& robots, int self, double accel,
                            const CheckedPath& own, std::span<const int> neighbors,
                            const PathBook& book, const PreviousChoice& previous,
                            const Params& params, const Arena& arena,
                            std::span<const Vec2> own_samples = {});

/// Whether `path` keeps required_clearance from every neighbour's path in `book` and stays in the
/// arena over the whole look-ahead (scored coordination's safety test).
bool keeps_clear(const std::vector<RobotView>& robots, int self, const Trajectory& path,
                 std::span<const int> neighbors, const PathBook& book, const Params& params,
                 const Arena& arena);

/// keeps_clear's wall rule alone, on positions sampled at the book's times along a path that
/// starts at `start`: no sample further out of the arena than the start.
bool stays_inside(std::span<const Vec2> samples, const Vec2& start, const RobotModel& model,
                  const Arena& arena);

}  // namespace multinav
