#include "scenes/params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "scenes/foundation/geometry.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/foundation/suggest.hpp"

namespace multinav {
namespace {

// The parameter table is the single place that knows each field: its name, unit, limits and doc.
// apply_param, check_params, params_to_json and param_table() all walk it, so adding a parameter
// means adding one row here (and the field in params.hpp). The row types:
// scenes/foundation/options.hpp.

using options::Choice;
using options::Flag;
using options::Integer;
using options::Real;
using ParamRow =
    options::Option<Params, PartialCoordination, OnViolation, ApproachProfile, RestTurn>;

constexpr std::array<std::pair<PartialCoordination, std::string_view>, 3> kPartialNames{{
    {PartialCoordination::tangent, "tangent"},
    {PartialCoordination::sampled, "sampled"},
    {PartialCoordination::scored, "scored"},
}};
constexpr std::array<std::pair<ApproachProfile, std::string_view>, 2> kApproachNames{{
    {ApproachProfile::uniform, "uniform"},
    {ApproachProfile::fastest, "fastest"},
}};
constexpr std::array<std::pair<RestTurn, std::string_view>, 2> kRestTurnNames{{
    {RestTurn::in_place, "in_place"},
    {RestTurn::arc, "arc"},
}};
constexpr std::array<std::pair<OnViolation, std::string_view>, 2> kViolationNames{{
    {OnViolation::stop, "stop"},
    {OnViolation::turn_in_place, "turn_in_place"},
}};

// Where a limit refers to another field (a_min <= a_max, approach_min_speed <= v_max), the row
// holds the widest value the other field allows and names the other field; check_params tests the
// relation itself.
constexpr std::array kRows{
    ParamRow{{"dt_s", "s", "Planning interval dT. safe: 2, paper: 16."},
             Real<Params>{&Params::dt_s, 0.1, 120}},
    ParamRow{{"horizon_s", "s",
              "Look-ahead of the critical test and of path checks. safe: 8, paper: = dT."},
             Real<Params>{&Params::horizon_s, 0.1, 240}},
    ParamRow{{"time_limit_s", "s",
              "Simulated time after which robots not yet arrived have failed. Unless the scene or "
              "--param sets it, a run's limit is max(this, 2 x the scene's longest straight-line "
              "time)."},
             Real<Params>{&Params::time_limit_s, 1, kMaxTimeLimitS}},
    ParamRow{{"physics_hz", "Hz", "Box2D sub-step rate."},
             Real<Params>{&Params::physics_hz, 10, 1000}},
    ParamRow{{"velocity_iterations", "", "Box2D velocity iterations per sub-step."},
             Integer<Params>{&Params::velocity_iterations, 1, 100}},
    ParamRow{{"position_iterations", "", "Box2D position iterations per sub-step."},
             Integer<Params>{&Params::position_iterations, 1, 100}},
    ParamRow{{"radius_m", "m", "Robot disk radius."}, Real<Params>{&Params::radius_m, 0.01, 10}},
    ParamRow{{"d_min_m", "m", "Critical distance, centre to centre; must exceed 2 * radius_m."},
             Real<Params>{&Params::d_min_m, 0.02, 100}},
    ParamRow{{"a_min", "m/s^2", "Smallest planner acceleration."},
             Real<Params>{&Params::a_min, 0, 10, false, false, "a_max"}},
    ParamRow{{"a_max", "m/s^2", "Largest planner acceleration."},
             Real<Params>{&Params::a_max, 0, 10, true}},
    ParamRow{{"v_max", "m/s", "Top speed; speed saturates there (not a violation)."},
             Real<Params>{&Params::v_max, 0, 50, true}},
    ParamRow{{"theta_max_deg", "deg", "Largest deviation from the goal line."},
             Real<Params>{&Params::theta_max_deg, 0, 180, true}},
    ParamRow{{"omega_max_deg_s", "deg/s", "Turn rate."},
             Real<Params>{&Params::omega_max_deg_s, 0, 3600, true}},
    ParamRow{{"b_max", "m/s^2",
              "Largest braking deceleration (final stop, slowing down in sampled coordination)."},
             Real<Params>{&Params::b_max, 0, 100, true}},
    ParamRow{{"approach_min_speed", "m/s",
              "Below this speed a robot in final approach first accelerates at a_max "
              "before braking (the paper's pure braking is unbounded as v -> 0)."},
             Real<Params>{&Params::approach_min_speed, 0, 50, false, false, "v_max"}},
    ParamRow{{"approach_profile", "",
              "Final approach: uniform braking from max(d_min, v^2/2b_max) (paper), or "
              "fastest: cruise and brake at b_max from the braking distance (safe)."},
             Choice<Params, ApproachProfile>{&Params::approach_profile, kApproachNames}},
    ParamRow{{"rest_turn", "",
              "How a robot at rest turns: in place, then drives off (paper), or along an "
              "arc while accelerating (safe)."},
             Choice<Params, RestTurn>{&Params::rest_turn, kRestTurnNames}},
    ParamRow{{"partial_coordination", "",
              "Partial coordination in Strategy 2: tangent (paper), sampled (first safe "
              "heading) or scored (earliest predicted arrival among safe motions; safe)."},
             Choice<Params, PartialCoordination>{&Params::partial_coordination, kPartialNames}},
    ParamRow{{"rounds", "", "Decision rounds per interval. safe: 10, paper: 1."},
             Integer<Params>{&Params::rounds, 1, 10}},
    ParamRow{{"on_violation", "",
              "Reaction to a violating plan: stop for the interval (paper) or "
              "saturate/clip/turn (safe)."},
             Choice<Params, OnViolation>{&Params::on_violation, kViolationNames}},
    ParamRow{{"parked_clearance_m", "m",
              "Clearance kept from parked robots, centre to centre; safe and paper: 2."},
             Real<Params>{&Params::parked_clearance_m, 0, 100}},
    ParamRow{{"path_clearance_m", "m",
              "Centre distance coordination keeps between look-ahead paths at equal times: "
              "2 r + measured tracking error + margin (safe: 1.3); paper: d_min."},
             Real<Params>{&Params::path_clearance_m, 0, 100}},
    ParamRow{{"squeeze_clearance_m", "m",
              "Last-resort centre distance from parked robots in sampled coordination, "
              "tried before stopping, so a robot boxed in by parked robots can get out."},
             Real<Params>{&Params::squeeze_clearance_m, 0, 100}},
    ParamRow{{"route_clearance_m", "m",
              "A robot whose straight line to its goal passes a parked robot closer than this "
              "heads for the next waypoint of the shortest route around them; 0: none. "
              "safe: 1.4, paper: 0."},
             Real<Params>{&Params::route_clearance_m, 0, 10}},
    ParamRow{{"blocked_after_s", "s",
              "A robot no closer to its goal for this long is blocked: right of way goes to the "
              "robot nearer its goal, and parked robots in its way step aside; 0: never. "
              "safe: 30, paper: 0."},
             Real<Params>{&Params::blocked_after_s, 0, 1e6}},
    ParamRow{{"approach_sees_others", "",
              "Whether robots in final approach keep watching for critical robots (safe) "
              "or drive in blindly (paper)."},
             Flag<Params>{&Params::approach_sees_others}},
    ParamRow{{"yield_to_parked", "",
              "Whether a robot whose most critical robot is parked or in final approach "
              "always yields to it."},
             Flag<Params>{&Params::yield_to_parked}},
    ParamRow{{"hysteresis_s", "s",
              "Scored coordination keeps its previous heading unless another candidate "
              "arrives this much earlier."},
             Real<Params>{&Params::hysteresis_s, 0, 60}},
    ParamRow{{"keep_right_s", "s",
              "Scored coordination: the extra cost of passing on the left, so that "
              "symmetric meetings resolve on one side."},
             Real<Params>{&Params::keep_right_s, 0, 60}},
    ParamRow{{"escapes_compete", "",
              "Scored coordination: a heading beyond theta_max kept from the previous "
              "interval competes only with the other escapes, once nothing within theta_max "
              "is safe (true), or is tried with the headings within theta_max (false)."},
             Flag<Params>{&Params::escapes_compete}},
    ParamRow{{"sample_step_deg", "deg", "Heading grid step of sampled partial coordination."},
             Real<Params>{&Params::sample_step_deg, 0.5, 45}},
    ParamRow{{"check_step_s", "s", "Time step of path-clearance checks over the look-ahead."},
             Real<Params>{&Params::check_step_s, 0.01, 10}},
    ParamRow{{"pfm_xi", "", "Potential field attraction gain xi."},
             Real<Params>{&Params::pfm_xi, 0, 1e3, true}},
    ParamRow{{"pfm_rho0_m", "m", "Potential field repulsion range rho0."},
             Real<Params>{&Params::pfm_rho0_m, 0, 1e3, true}},
    ParamRow{{"pfm_eta", "", "Potential field repulsion gain eta."},
             Real<Params>{&Params::pfm_eta, 0, 1e6}},
    ParamRow{{"pfm_k", "", "Potential field acceleration per unit force k."},
             Real<Params>{&Params::pfm_k, 0, 10}},
    ParamRow{{"pfm_dead_ahead_deg", "deg",
              "Half-width of the dead-ahead cone in which the robot keeps to the right."},
             Real<Params>{&Params::pfm_dead_ahead_deg, 0, 45}},
    ParamRow{
        {"oracle_deviation_step_deg", "deg", "Oracle: deviation grid step (SPEC 5: 1).", "oracle"},
        Real<Params>{&Params::oracle_deviation_step_deg, 0, 90, true}},
    ParamRow{
        {"oracle_accel_steps", "",
         "Oracle: accelerations on the grid, evenly spaced from a_min to a_max (1: a_max only).",
         "oracle"},
        Integer<Params>{&Params::oracle_accel_steps, 1, 1000}},
    ParamRow{{"orca_time_horizon_s", "s",
              "ORCA: time horizon tau of the robot-robot velocity obstacles.", "orca"},
             Real<Params>{&Params::orca_time_horizon_s, 0.1, 100}},
    ParamRow{{"orca_obstacle_time_horizon_s", "s",
              "ORCA: time horizon of the walls' velocity obstacles.", "orca"},
             Real<Params>{&Params::orca_obstacle_time_horizon_s, 0.1, 100}},
    ParamRow{{"orca_neighbor_dist_m", "m",
              "ORCA: robots whose centres are farther than this are ignored.", "orca"},
             Real<Params>{&Params::orca_neighbor_dist_m, 0, 100}},
    ParamRow{{"orca_max_neighbors", "", "ORCA: nearest neighbours that get a half-plane.", "orca"},
             Integer<Params>{&Params::orca_max_neighbors, 0, 1000}},
    ParamRow{{"orca_radius_margin_m", "m",
              "ORCA: added to the sum of the radii in every velocity obstacle, for the "
              "tracking error of a robot that cannot take ORCA's velocity at once.",
              "orca"},
             Real<Params>{&Params::orca_radius_margin_m, 0, 10}},
    ParamRow{{"orca_perturbation_speed", "m/s",
              "ORCA: largest random change of the preferred velocity, seeded per robot and "
              "interval, which breaks the exact symmetry in which robots stop facing "
              "each other.",
              "orca"},
             Real<Params>{&Params::orca_perturbation_speed, 0, 1}},
};

template <typename Enum, std::size_t N>
std::string_view enum_name(const std::array<std::pair<Enum, std::string_view>, N>& names,
                           Enum value) {
  return options::choice_name<Enum>(names, value);
}

std::string unknown_name_message(std::string_view name) {
  std::vector<std::string_view> names;
  names.reserve(kRows.size());
  for (const ParamRow& row : kRows) names.push_back(row.info.name);
  return "unknown parameter \"" + std::string(name) + "\"" + did_you_mean(name, names);
}

}  // namespace

double Params::theta_max_rad() const {
  return deg_to_rad(theta_max_deg);
}

double Params::omega_max_rad_s() const {
  return deg_to_rad(omega_max_deg_s);
}

int Params::substeps_per_interval() const {
  // The epsilon keeps 2 s * 60 Hz at 120 steps although the product may come out as 120.0000001.
  return static_cast<int>(std::ceil(dt_s * physics_hz - 1e-9));
}

Params preset_params(Preset preset) {
  Params params;
  if (preset == Preset::paper) {
    params.dt_s = 16.0;
    params.horizon_s = 16.0;
    params.partial_coordination = PartialCoordination::tangent;
    params.rounds = 1;
    params.on_violation = OnViolation::stop;
    params.approach_sees_others = false;
    params.yield_to_parked = false;
    params.approach_profile = ApproachProfile::uniform;
    params.rest_turn = RestTurn::in_place;
    params.path_clearance_m = 3.2;
    params.route_clearance_m = 0.0;
    params.blocked_after_s = 0.0;
  }
  return params;
}

std::optional<Preset> parse_preset(std::string_view name) {
  for (const auto& [preset, text] : kPresetNames) {
    if (text == name) return preset;
  }
  return std::nullopt;
}

std::string_view preset_name(Preset preset) {
  return enum_name(kPresetNames, preset);
}

std::string_view partial_coordination_name(PartialCoordination p) {
  return enum_name(kPartialNames, p);
}

std::string_view on_violation_name(OnViolation v) {
  return enum_name(kViolationNames, v);
}

std::string_view approach_profile_name(ApproachProfile v) {
  return enum_name(kApproachNames, v);
}

std::string_view rest_turn_name(RestTurn v) {
  return enum_name(kRestTurnNames, v);
}

std::span<const ParamInfo> param_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> out;
    for (const ParamRow& row : kRows) {
      out.push_back({row.info.name, row.info.unit, options::allowed_text(row), row.info.doc,
                     row.info.planner});
    }
    return out;
  }();
  return infos;
}

std::string apply_param(Params& params, std::string_view name, const nlohmann::json& value) {
  const ParamRow* row = options::find<Params>(std::span<const ParamRow>(kRows), name);
  return row ? options::apply(*row, params, value) : unknown_name_message(name);
}

std::string check_params(const Params& params) {
  const std::string problem = options::check<Params>(std::span<const ParamRow>(kRows), params);
  if (!problem.empty()) return problem;
  if (!(params.a_min <= params.a_max)) {
    return "a_min (" + number_text(params.a_min) + ") must not exceed a_max (" +
           number_text(params.a_max) + ")";
  }
  if (!(params.approach_min_speed <= params.v_max)) {
    return "approach_min_speed (" + number_text(params.approach_min_speed) +
           ") must not exceed v_max (" + number_text(params.v_max) + ")";
  }
  if (!(params.d_min_m > 2.0 * params.radius_m)) {
    return "d_min_m (" + number_text(params.d_min_m) + ") must exceed 2 * radius_m (" +
           number_text(2.0 * params.radius_m) + ")";
  }
  return {};
}

nlohmann::json params_to_json(const Params& params, std::optional<std::string_view> planner) {
  nlohmann::json out = nlohmann::json::object();
  for (const ParamRow& row : kRows) {
    if (planner && !row.info.planner.empty() && row.info.planner != *planner) continue;
    out[std::string(row.info.name)] = options::value_of(row, params);
  }
  return out;
}

}  // namespace multinav
