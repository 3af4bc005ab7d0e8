// The ORCA baseline (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision avoidance",
// ISRR 2009 / STAR 70, 2011), written from the paper: every neighbour within
// orca_neighbor_dist_m gives a half-plane of permitted velocities over the time horizon tau, each
// robot taking half the avoidance; the arena's walls give half-planes of their own over the
// obstacle horizon, with full responsibility; the velocity closest to the preferred one (towards
// the goal at v_max) inside the speed disc and the half-planes comes from the linear programs in
// orca_lp.hpp. Our robots are not holonomic, so the velocity is then turned into the deviation and
// acceleration they can follow (docs/planners.md says what that costs).
#pragma once

#include <array>

#include "planners/orca_lp.hpp"
#include "planners/planner.hpp"

namespace multinav {

/// The ORCA half-plane of velocities for robot A against neighbour B (paper, section 4): the
/// velocity obstacle of B for A over horizon `tau`, the smallest change u of the relative velocity
/// vA - vB that leaves it (its boundary is the cut-off circle or a leg of the truncated cone), and
/// the half-plane {v : (v - (vA + responsibility u)) . n >= 0}, n the obstacle's outward normal
/// there. `relative_position` is pB - pA; `combined_radius` rA + rB (+ margin). When the disks
/// already overlap, the cone is cut off at `dt` (the decision period) instead: the velocity that
/// separates them within one decision. Responsibility 0.5 is the reciprocal share; 1 when B
/// will not react.
HalfPlane orca_half_plane(const Vec2& relative_position, const Vec2& velocity_a,
                          const Vec2& velocity_b, double combined_radius, double tau, double dt,
                          double responsibility);

/// The half-plane that keeps a disk of radius `radius` at `position` inside the wall
/// {x : normal . x >= offset} (normal: unit, pointing into the arena) for `tau`: a wall seen from
/// inside the arena is a half-plane obstacle, whose velocity obstacle is exactly a half-plane. Full
/// responsibility; an overlapping disk must leave within `dt`.
HalfPlane wall_half_plane(const Vec2& position, const Vec2& normal, double offset, double radius,
                          double tau, double dt);

/// The preferred velocity: towards the goal at v_max, slowing so that braking at b_max stops on it.
Vec2 orca_preferred_velocity(const RobotView& robot);

/// The velocity ORCA assumes for a robot in its end game, which does not react: parked, none;
/// else its speed along the line to its goal, where its final approach takes it [ours].
Vec2 end_game_velocity(const RobotView& robot);

/// The command a non-holonomic robot can follow towards velocity `target` within one decision
/// period: the heading turns by at most omega_max dt and stays within theta_max of the goal line;
/// the speed aims at |target| times the cosine of the heading error still left (a robot facing away
/// from where it should go slows down rather than drive the wrong way), within [-b_max, a_max].
PlanCommand orca_command(const RobotView& robot, const Vec2& target, const Params& params);

class OrcaPlanner final : public Planner {
 public:
  std::string_view name() const override { return "orca"; }
  PlanCommand plan(const PlanRequest& request) const override;
  PlannerTraits traits() const override { return {true, true}; }
  std::span<const ParamDefault> param_defaults() const override { return kDefaults; }
  /// Pure ORCA: every robot takes its half of each avoidance by itself, and Strategy 2's
  /// yielding, which keeps paths apart by more than ORCA's close passes, only fights it (robots
  /// held apart until the time limit).
  Strategy default_strategy() const override { return Strategy::one; }

  /// ORCA's velocity for the request's robot (before the non-holonomic command; for tests).
  OrcaLpResult velocity(const PlanRequest& request) const;

 private:
  // ORCA's preferred velocity brakes at b_max onto the goal; the shared final approach brakes
  // uniformly from d_min instead (21 s for the last 3.2 m at top speed) unless the robot is slower
  // than approach_min_speed: at v_max, ORCA's robots arrive the fastest way, as its own preferred
  // velocity would (SPEC 0 allows that profile). A scene that lowers v_max must lower this too.
  // ORCA decides every 0.2 s (the reference library's examples use 0.25 s; a 2 s period lets robots
  // drive 0.6 m on a stale decision). The look-ahead of the critical test and of path checks
  // shrinks with it: ORCA needs neither, every robot being planned each period anyway. One
  // decision round: Strategy 2's extra rounds re-pick paths 3.2 m apart (path_clearance_m), which
  // ORCA's robots, passing 1.1 m apart, never are; with them robots that meet stop for good.
  // Turning in place on a violation, also under the paper preset: with a 0.2 s period a robot
  // turns at most 9 deg per decision, so one starting more than theta_max off its goal line
  // violates for several decisions, and the paper's stop rule (stop, keep the heading) would hold
  // it there forever.
  static constexpr std::array<ParamDefault, 5> kDefaults{{{"dt_s", "0.2"},
                                                          {"horizon_s", "4"},
                                                          {"rounds", "1"},
                                                          {"approach_min_speed", "0.3"},
                                                          {"on_violation", "\"turn_in_place\""}}};
};

}  // namespace multinav
