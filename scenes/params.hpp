// Every mechanic's parameter, with its default and unit (SPEC sections 0-7); the limits of each are
// written once, in the table of params.cpp (printed in docs/scene-format.md).
// A preset only sets defaults; a scene's "params" override the preset; the command line overrides
// both. Values are validated once, where they enter (apply_param), against the table below.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "scenes/robot_body.hpp"

namespace multinav {

enum class Preset { safe, paper };
enum class PartialCoordination { tangent, sampled, scored };
enum class OnViolation { stop, turn_in_place };
enum class ApproachProfile { uniform, fastest };
enum class RestTurn { in_place, arc };

/// A run's automatic time limit, in multiples of its scene's longest straight-line time (the
/// fastest time of its farthest robot alone): room for detours and waiting, so that no valid scene
/// is unfinishable by its time limit alone. Measured: in the 1000-robot scene at the paper's
/// density, every robot that arrives does so within 1.5 times; the 640 s floor covers small
/// crowded scenes; 3 times would raise the run's memory bound there past the default budget
/// (coordination/cost.hpp) [ours].
inline constexpr double kTimeLimitPerStraightTime = 2.0;
/// Largest time_limit_s [s].
inline constexpr double kMaxTimeLimitS = 1e6;

struct Params {
  // --- time (SPEC 2) ---
  /// Planning interval dT [s]. safe: 2, paper: 16.
  double dt_s = 2.0;
  /// Look-ahead of the critical test and of path checks [s]. safe: 8, paper: = dT.
  double horizon_s = 8.0;
  /// Simulated time after which robots not yet arrived have failed [s]. Unless a scene or the
  /// command line sets it, a run's limit follows its scene: max(this, kTimeLimitPerStraightTime
  /// times the scene's longest straight-line time) (params_in_force, issue 25) [ours].
  double time_limit_s = 640.0;
  /// Box2D sub-step rate [Hz].
  double physics_hz = 60.0;
  /// Box2D velocity iterations per sub-step.
  int velocity_iterations = 8;
  /// Box2D position iterations per sub-step.
  int position_iterations = 3;

  // --- robots (SPEC 1) ---
  // radius_m, v_max, a_min, a_max and b_max are the fleet's default model: what every robot gets
  // for each of these fields its scene entry leaves out. Their defaults and units are RobotModel's
  // (scenes/robot_body.hpp); only scenes/robot_model.cpp reads them, to build each robot's model.
  double radius_m = RobotModel{}.radius_m;
  /// Critical distance, centre to centre [m]; must exceed 2 * radius_m.
  double d_min_m = 3.2;
  double a_min = RobotModel{}.a_min;
  double a_max = RobotModel{}.a_max;
  double v_max = RobotModel{}.v_max;
  /// Largest deviation from the goal line [deg].
  double theta_max_deg = 90.0;
  /// Turn rate [deg/s].
  double omega_max_deg_s = 45.0;
  double b_max = RobotModel{}.b_max;
  /// Below this speed a robot in final approach first accelerates at a_max before braking, instead
  /// of the paper's pure uniform braking, which would take 2 d / v: unbounded as v -> 0 [m/s].
  /// [ours]
  double approach_min_speed = 0.1;
  /// Final approach: `uniform` braking from max(d_min, v^2 / 2 b_max), T_rem = 2 d / v (paper), or
  /// `fastest`: cruise at up to v_max and brake at b_max to stop on the goal, starting at the
  /// braking distance, the profile the straight-line bound assumes (safe). [ours]
  ApproachProfile approach_profile = ApproachProfile::fastest;
  /// How a robot at rest turns: `in_place` and then drives off (paper preset), or along an `arc`
  /// accelerating as it turns, as the SPEC's segment rule says for moving robots (safe). [ours]
  RestTurn rest_turn = RestTurn::arc;

  // --- coordination (SPEC 0, 3, 4, 7) ---
  /// Partial coordination of the yielding robot in Strategy 2: tangent (paper), sampled (the
  /// first safe heading nearest the goal line), or scored (safe: the candidate motion with the
  /// earliest predicted arrival among the safe ones). [ours: sampled, scored]
  PartialCoordination partial_coordination = PartialCoordination::scored;
  /// Decision rounds per interval. safe: 10 (rounds stop as soon as nothing changes;
  /// circles of 16 and 32 robots need that many to settle), paper: 1.
  int rounds = 10;
  /// Reaction to a violating plan: stop for the interval (paper) or saturate/clip/turn (safe).
  OnViolation on_violation = OnViolation::turn_in_place;
  /// Clearance kept from parked robots, centre to centre [m]; safe and paper: 2.
  double parked_clearance_m = 2.0;
  /// Centre distance that partial coordination and decision rounds keep between the look-ahead
  /// paths of two robots at equal times [m]. paper: d_min (3.2); safe: 1.3, derived
  /// from a measurement (docs/coordination.md): 2 radius_m + the largest Box2D tracking error
  /// measured (below 1e-5 m) + a margin of 0.3 m for others changing their plans after the
  /// interval. In `scored` it holds for parked robots too. [ours: separate from d_min]
  double path_clearance_m = 1.3;
  /// Last-resort centre distance from parked robots in sampled partial coordination, tried before
  /// stopping: a robot boxed in by parked robots (goals may be parked_clearance_m apart) would
  /// otherwise wait forever [m]. [ours]
  double squeeze_clearance_m = 1.2;
  /// Routing around parked robots: a robot whose straight line to its goal passes a parked robot
  /// closer than this heads for the next waypoint of the shortest route that keeps this distance
  /// (coordination/route.hpp); 0: none. safe: 1.4 (squeeze_clearance_m, kept from parked robots,
  /// plus 0.2 for the route grid), paper: 0 [m]. [ours]
  double route_clearance_m = 1.4;
  /// A robot that has come no closer to its goal for this long is blocked [s]: in a conflict with
  /// it, right of way goes to the robot nearer its goal, and parked robots in its way step aside
  /// and come back once it has passed (coordination/step_aside.hpp); 0: never. safe: 30,
  /// paper: 0. [ours]
  double blocked_after_s = 30.0;
  /// Whether robots in final approach keep watching for critical robots (safe) or drive in
  /// blindly (paper).
  bool approach_sees_others = true;
  /// Whether a robot whose most critical robot is parked or in final approach always yields to it.
  bool yield_to_parked = true;
  /// Scored coordination: a robot keeps its previous coordinated heading (relative to the goal
  /// line) unless another candidate arrives this much earlier [s]. [ours]
  double hysteresis_s = 1.0;
  /// Scored coordination: what passing on the left (a counter-clockwise deviation) costs over
  /// passing on the right [s], so that symmetric meetings resolve on one side. [ours]
  double keep_right_s = 0.5;
  /// Scored coordination: whether the previous interval's heading, when it lies beyond theta_max
  /// of this interval's goal line (an escape heading), is tried only among this interval's
  /// escapes, once nothing within theta_max is safe (true), or first, with the headings within
  /// theta_max (false, as before). Why: docs/coordination.md. The paper preset does not use
  /// scored coordination. [ours]
  bool escapes_compete = true;
  /// Heading grid step of sampled partial coordination [deg].
  double sample_step_deg = 5.0;
  /// Time step of path-clearance checks over the look-ahead [s].
  double check_step_s = 0.25;

  // --- potential field (SPEC 6) ---
  /// Attraction gain xi [1/s^2-ish, force units].
  double pfm_xi = 1.0;
  /// Repulsion range rho0 [m].
  double pfm_rho0_m = 6.4;
  /// Repulsion gain eta.
  double pfm_eta = 5.2;
  /// Acceleration per unit force k.
  double pfm_k = 0.005;
  /// Half-width of the "dead ahead" cone in which the robot keeps to the right [deg].
  double pfm_dead_ahead_deg = 5.0;

  // --- oracle (SPEC 5), the network's teacher ---
  /// Deviation grid step [deg]; 1 (SPEC 5).
  double oracle_deviation_step_deg = 1.0;
  /// Accelerations on the grid, evenly spaced from a_min to a_max inclusive; 10. With 1 only a_max
  /// is tried.
  int oracle_accel_steps = 10;

  // --- ORCA baseline (issue 10; van den Berg et al. 2011) [ours: not in the paper or SPEC] ---
  /// Time horizon tau of the robot-robot velocity obstacles [s].
  double orca_time_horizon_s = 5.0;
  /// Time horizon of the walls' velocity obstacles [s].
  double orca_obstacle_time_horizon_s = 2.0;
  /// Robots whose centres are farther than this are ignored [m].
  double orca_neighbor_dist_m = 6.0;
  /// Nearest neighbours that get a half-plane.
  int orca_max_neighbors = 10;
  /// Added to the sum of the radii in every velocity obstacle, covering the tracking error of a
  /// robot that cannot take ORCA's velocity at once [m]. [ours]
  double orca_radius_margin_m = 0.1;
  /// Largest random change of the preferred velocity, seeded per robot and interval: breaks the
  /// exact symmetry in which ORCA's robots stop facing each other (the reference library's
  /// examples do the same) [m/s].
  double orca_perturbation_speed = 0.01;

  double theta_max_rad() const;
  double omega_max_rad_s() const;
  /// Check steps covering `duration_s`: max(1, ceil(duration_s / check_step_s - slack)). The
  /// interval checks (coordination's leaves_arena and free plans, the oracle's and the training
  /// penalty's wall and contact samples) use slack 0; the analytic executor, the oracle's
  /// look-ahead and the last braking pass use 1e-9, which forgives a quotient that rounding lifted
  /// just above a whole number. Both are kept as they were (the goldens depend on them).
  int check_steps(double duration_s, double slack = 0.0) const {
    return std::max(1, static_cast<int>(std::ceil(duration_s / check_step_s - slack)));
  }
  /// Sub-steps per interval: dt_s * physics_hz rounded up, so that each step is <= 1/physics_hz.
  int substeps_per_interval() const;
};

/// Every preset with its name (in files and on the command line).
inline constexpr std::array<std::pair<Preset, std::string_view>, 2> kPresetNames{{
    {Preset::safe, "safe"},
    {Preset::paper, "paper"},
}};

/// The defaults of a preset (SPEC section 0).
Params preset_params(Preset preset);

std::optional<Preset> parse_preset(std::string_view name);
std::string_view preset_name(Preset preset);
std::string_view partial_coordination_name(PartialCoordination p);
std::string_view on_violation_name(OnViolation v);
std::string_view approach_profile_name(ApproachProfile v);
std::string_view rest_turn_name(RestTurn v);

/// A parameter's declaration: its name in files and on the command line, unit, limits and meaning.
struct ParamInfo {
  std::string_view name;
  std::string_view unit;
  /// Human-readable allowed values, from the row's limits: "[0.1, 120]", "tangent|sampled|scored".
  std::string allowed;
  std::string_view doc;
  /// The one planner that reads it (e.g. "orca"); empty: the model or coordination, read by all.
  std::string_view planner = {};
};

/// A default a planner declares over its preset's (planners/planner.hpp): a parameter name and its
/// value as JSON text, applied by apply_param so that it is checked like any other value.
struct ParamDefault {
  std::string_view name;
  std::string_view json_value;
};

/// Every parameter, in report order.
std::span<const ParamInfo> param_table();

/// Sets one parameter from a JSON value. On a wrong name, type or range returns the message
/// (without the file name: the caller knows where the value came from); on success an empty string.
std::string apply_param(Params& params, std::string_view name, const nlohmann::json& value);

/// Checks the relations between parameters (a_min <= a_max, d_min > 2 r, ...) once all overrides
/// are in. Empty when consistent, else the first problem.
std::string check_params(const Params& params);

/// Every parameter as a JSON object (the report's "params"). Given a planner name, parameters
/// read only by another planner are left out, so adding a planner's parameters leaves the reports
/// of the other planners as they were.
nlohmann::json params_to_json(const Params& params,
                              std::optional<std::string_view> planner = std::nullopt);

}  // namespace multinav
