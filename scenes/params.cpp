#include "scenes/params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "scenes/foundation/geometry.hpp"
#include "scenes/foundation/json_input.hpp"

namespace multinav {
namespace {

// The parameter table is the single place that knows each field: its name, unit, limits and doc.
// apply_param, check_params, params_to_json and param_table() all walk it, so adding a parameter
// means adding one row here (and the field in params.hpp).

/// Numeric limits of a double field; an open end excludes the bound itself.
struct DoubleField {
  double Params::*member;
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
};

struct IntField {
  int Params::*member;
  int lo;
  int hi;
};

struct BoolField {
  bool Params::*member;
};

template <typename Enum>
struct EnumField {
  Enum Params::*member;
};

using Field = std::variant<DoubleField, IntField, BoolField, EnumField<PartialCoordination>,
                           EnumField<OnViolation>, EnumField<ApproachProfile>, EnumField<RestTurn>>;

struct ParamDescriptor {
  ParamInfo info;
  Field field;
};

constexpr DoubleField closed(double Params::*member, double lo, double hi) {
  return {member, lo, hi, false, false};
}
constexpr DoubleField open_closed(double Params::*member, double lo, double hi) {
  return {member, lo, hi, true, false};
}

// Where a limit refers to another field (a_min <= a_max, approach_min_speed <= v_max), the row
// holds the widest value the other field allows; check_params tests the relation itself.
constexpr std::array kDescriptors{
    ParamDescriptor{{"dt_s", "s", "[0.1, 120]", "Planning interval dT. safe: 2, paper: 16."},
                    closed(&Params::dt_s, 0.1, 120)},
    ParamDescriptor{{"horizon_s", "s", "[0.1, 240]",
                     "Look-ahead of the critical test and of path checks. safe: 8, paper: = dT."},
                    closed(&Params::horizon_s, 0.1, 240)},
    ParamDescriptor{{"time_limit_s", "s", "[1, 1e6]",
                     "Simulated time after which robots not yet arrived have failed."},
                    closed(&Params::time_limit_s, 1, 1e6)},
    ParamDescriptor{{"physics_hz", "Hz", "[10, 1000]", "Box2D sub-step rate."},
                    closed(&Params::physics_hz, 10, 1000)},
    ParamDescriptor{
        {"velocity_iterations", "", "[1, 100]", "Box2D velocity iterations per sub-step."},
        IntField{&Params::velocity_iterations, 1, 100}},
    ParamDescriptor{
        {"position_iterations", "", "[1, 100]", "Box2D position iterations per sub-step."},
        IntField{&Params::position_iterations, 1, 100}},
    ParamDescriptor{{"radius_m", "m", "[0.01, 10]", "Robot disk radius."},
                    closed(&Params::radius_m, 0.01, 10)},
    ParamDescriptor{{"d_min_m", "m", "[0.02, 100]",
                     "Critical distance, centre to centre; must exceed 2 * radius_m."},
                    closed(&Params::d_min_m, 0.02, 100)},
    ParamDescriptor{{"a_min", "m/s^2", "[0, a_max]", "Smallest planner acceleration."},
                    closed(&Params::a_min, 0, 10)},
    ParamDescriptor{{"a_max", "m/s^2", "(0, 10]", "Largest planner acceleration."},
                    open_closed(&Params::a_max, 0, 10)},
    ParamDescriptor{
        {"v_max", "m/s", "(0, 50]", "Top speed; speed saturates there (not a violation)."},
        open_closed(&Params::v_max, 0, 50)},
    ParamDescriptor{{"theta_max_deg", "deg", "(0, 180]", "Largest deviation from the goal line."},
                    open_closed(&Params::theta_max_deg, 0, 180)},
    ParamDescriptor{{"omega_max_deg_s", "deg/s", "(0, 3600]", "Turn rate."},
                    open_closed(&Params::omega_max_deg_s, 0, 3600)},
    ParamDescriptor{
        {"b_max", "m/s^2", "(0, 100]",
         "Largest braking deceleration (final stop, slowing down in sampled coordination)."},
        open_closed(&Params::b_max, 0, 100)},
    ParamDescriptor{{"approach_min_speed", "m/s", "[0, v_max]",
                     "Below this speed a robot in final approach first accelerates at a_max "
                     "before braking (the paper's pure braking is unbounded as v -> 0)."},
                    closed(&Params::approach_min_speed, 0, 50)},
    ParamDescriptor{{"approach_profile", "", "uniform|fastest",
                     "Final approach: uniform braking from max(d_min, v^2/2b_max) (paper), or "
                     "fastest: cruise and brake at b_max from the braking distance (safe)."},
                    EnumField<ApproachProfile>{&Params::approach_profile}},
    ParamDescriptor{{"rest_turn", "", "in_place|arc",
                     "How a robot at rest turns: in place, then drives off (paper), or along an "
                     "arc while accelerating (safe)."},
                    EnumField<RestTurn>{&Params::rest_turn}},
    ParamDescriptor{{"partial_coordination", "", "tangent|sampled|scored",
                     "Partial coordination in Strategy 2: tangent (paper), sampled (first safe "
                     "heading) or scored (earliest predicted arrival among safe motions; safe)."},
                    EnumField<PartialCoordination>{&Params::partial_coordination}},
    ParamDescriptor{{"rounds", "", "[1, 10]", "Decision rounds per interval. safe: 10, paper: 1."},
                    IntField{&Params::rounds, 1, 10}},
    ParamDescriptor{{"on_violation", "", "stop|turn_in_place",
                     "Reaction to a violating plan: stop for the interval (paper) or "
                     "saturate/clip/turn (safe)."},
                    EnumField<OnViolation>{&Params::on_violation}},
    ParamDescriptor{{"parked_clearance_m", "m", "[0, 100]",
                     "Clearance kept from parked robots, centre to centre; safe and paper: 2."},
                    closed(&Params::parked_clearance_m, 0, 100)},
    ParamDescriptor{{"path_clearance_m", "m", "[0, 100]",
                     "Centre distance coordination keeps between look-ahead paths at equal times: "
                     "2 r + measured tracking error + margin (safe: 1.3); paper: d_min."},
                    closed(&Params::path_clearance_m, 0, 100)},
    ParamDescriptor{{"squeeze_clearance_m", "m", "[0, 100]",
                     "Last-resort centre distance from parked robots in sampled coordination, "
                     "tried before stopping, so a robot boxed in by parked robots can get out."},
                    closed(&Params::squeeze_clearance_m, 0, 100)},
    ParamDescriptor{{"approach_sees_others", "", "true|false",
                     "Whether robots in final approach keep watching for critical robots (safe) "
                     "or drive in blindly (paper)."},
                    BoolField{&Params::approach_sees_others}},
    ParamDescriptor{{"yield_to_parked", "", "true|false",
                     "Whether a robot whose most critical robot is parked or in final approach "
                     "always yields to it."},
                    BoolField{&Params::yield_to_parked}},
    ParamDescriptor{{"hysteresis_s", "s", "[0, 60]",
                     "Scored coordination keeps its previous heading unless another candidate "
                     "arrives this much earlier."},
                    closed(&Params::hysteresis_s, 0, 60)},
    ParamDescriptor{{"keep_right_s", "s", "[0, 60]",
                     "Scored coordination: the extra cost of passing on the left, so that "
                     "symmetric meetings resolve on one side."},
                    closed(&Params::keep_right_s, 0, 60)},
    ParamDescriptor{{"sample_step_deg", "deg", "[0.5, 45]",
                     "Heading grid step of sampled partial coordination."},
                    closed(&Params::sample_step_deg, 0.5, 45)},
    ParamDescriptor{{"check_step_s", "s", "[0.01, 10]",
                     "Time step of path-clearance checks over the look-ahead."},
                    closed(&Params::check_step_s, 0.01, 10)},
    ParamDescriptor{{"pfm_xi", "", "(0, 1e3]", "Potential field attraction gain xi."},
                    open_closed(&Params::pfm_xi, 0, 1e3)},
    ParamDescriptor{{"pfm_rho0_m", "m", "(0, 1e3]", "Potential field repulsion range rho0."},
                    open_closed(&Params::pfm_rho0_m, 0, 1e3)},
    ParamDescriptor{{"pfm_eta", "", "[0, 1e6]", "Potential field repulsion gain eta."},
                    closed(&Params::pfm_eta, 0, 1e6)},
    ParamDescriptor{{"pfm_k", "", "[0, 10]", "Potential field acceleration per unit force k."},
                    closed(&Params::pfm_k, 0, 10)},
    ParamDescriptor{{"pfm_dead_ahead_deg", "deg", "[0, 45]",
                     "Half-width of the dead-ahead cone in which the robot keeps to the right."},
                    closed(&Params::pfm_dead_ahead_deg, 0, 45)},
    ParamDescriptor{{"orca_time_horizon_s", "s", "[0.1, 100]",
                     "ORCA: time horizon tau of the robot-robot velocity obstacles.", "orca"},
                    closed(&Params::orca_time_horizon_s, 0.1, 100)},
    ParamDescriptor{{"orca_obstacle_time_horizon_s", "s", "[0.1, 100]",
                     "ORCA: time horizon of the walls' velocity obstacles.", "orca"},
                    closed(&Params::orca_obstacle_time_horizon_s, 0.1, 100)},
    ParamDescriptor{{"orca_neighbor_dist_m", "m", "[0, 100]",
                     "ORCA: robots whose centres are farther than this are ignored.", "orca"},
                    closed(&Params::orca_neighbor_dist_m, 0, 100)},
    ParamDescriptor{{"orca_max_neighbors", "", "[0, 1000]",
                     "ORCA: nearest neighbours that get a half-plane.", "orca"},
                    IntField{&Params::orca_max_neighbors, 0, 1000}},
    ParamDescriptor{{"orca_radius_margin_m", "m", "[0, 10]",
                     "ORCA: added to the sum of the radii in every velocity obstacle, for the "
                     "tracking error of a robot that cannot take ORCA's velocity at once.",
                     "orca"},
                    closed(&Params::orca_radius_margin_m, 0, 10)},
    ParamDescriptor{{"orca_perturbation_speed", "m/s", "[0, 1]",
                     "ORCA: largest random change of the preferred velocity, seeded per robot and "
                     "interval, which breaks the exact symmetry in which robots stop facing "
                     "each other.",
                     "orca"},
                    closed(&Params::orca_perturbation_speed, 0, 1)},
};

constexpr auto kInfos = [] {
  std::array<ParamInfo, kDescriptors.size()> infos{};
  for (std::size_t i = 0; i < kDescriptors.size(); ++i) infos[i] = kDescriptors[i].info;
  return infos;
}();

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

constexpr const auto& enum_names(PartialCoordination) {
  return kPartialNames;
}
constexpr const auto& enum_names(OnViolation) {
  return kViolationNames;
}
constexpr const auto& enum_names(ApproachProfile) {
  return kApproachNames;
}
constexpr const auto& enum_names(RestTurn) {
  return kRestTurnNames;
}

template <typename Enum>
std::string_view enum_name(Enum value) {
  for (const auto& [e, name] : enum_names(value)) {
    if (e == value) return name;
  }
  return "?";
}

template <typename Enum>
std::string enum_choices() {
  std::string out;
  for (const auto& [e, name] : enum_names(Enum{})) {
    if (!out.empty()) out += ", ";
    out += '"' + std::string(name) + '"';
  }
  return out;
}

bool in_range(const DoubleField& f, double v) {
  if (!std::isfinite(v)) return false;
  if (f.lo_open ? !(v > f.lo) : !(v >= f.lo)) return false;
  if (f.hi_open ? !(v < f.hi) : !(v <= f.hi)) return false;
  return true;
}

/// Levenshtein distance, for "did you mean" suggestions; names are short.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string unknown_name_message(std::string_view name) {
  std::string message = "unknown parameter \"" + std::string(name) + "\"";
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const ParamInfo& info : kInfos) {
    const std::size_t d = edit_distance(name, info.name);
    if (d < best_distance) {
      best_distance = d;
      best = info.name;
    }
  }
  // Only suggest what looks like a typo, not an unrelated name.
  const bool close = best_distance <= std::max<std::size_t>(2, best.size() / 3);
  const bool prefix = !name.empty() && best.size() > name.size() && best.starts_with(name);
  if (close || prefix) message += "; did you mean \"" + std::string(best) + "\"?";
  return message;
}

// --- per-kind operations, used through std::visit ---

std::string set_field(Params& params, const DoubleField& f, std::string_view allowed,
                      const nlohmann::json& value) {
  if (!value.is_number()) return "expected a number, got " + json_type_name(value);
  const double v = value.get<double>();
  if (!std::isfinite(v)) return "expected a finite number";
  if (!in_range(f, v)) return out_of_range_problem(number_text(v), allowed);
  params.*f.member = v;
  return {};
}

std::string set_field(Params& params, const IntField& f, std::string_view allowed,
                      const nlohmann::json& value) {
  if (!value.is_number_integer() && !value.is_number_unsigned()) {
    return "expected an integer, got " + json_type_name(value);
  }
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    // nlohmann stores every non-negative integer as unsigned, so the lower limit applies here too.
    if (v < static_cast<std::uint64_t>(f.lo) || v > static_cast<std::uint64_t>(f.hi)) {
      return out_of_range_problem(value.dump(), allowed);
    }
    params.*f.member = static_cast<int>(v);
    return {};
  }
  const auto v = value.get<std::int64_t>();
  if (v < f.lo || v > f.hi) return out_of_range_problem(value.dump(), allowed);
  params.*f.member = static_cast<int>(v);
  return {};
}

std::string set_field(Params& params, const BoolField& f, std::string_view,
                      const nlohmann::json& value) {
  if (!value.is_boolean()) return "expected true or false, got " + json_type_name(value);
  params.*f.member = value.get<bool>();
  return {};
}

template <typename Enum>
std::string set_field(Params& params, const EnumField<Enum>& f, std::string_view,
                      const nlohmann::json& value) {
  if (value.is_string()) {
    const auto& text = value.get_ref<const std::string&>();
    for (const auto& [e, name] : enum_names(Enum{})) {
      if (text == name) {
        params.*f.member = e;
        return {};
      }
    }
    return not_one_of_problem(text, enum_choices<Enum>());
  }
  return "expected a string (one of " + enum_choices<Enum>() + "), got " + json_type_name(value);
}

nlohmann::json get_field(const Params& params, const DoubleField& f) {
  return params.*f.member;
}
nlohmann::json get_field(const Params& params, const IntField& f) {
  return params.*f.member;
}
nlohmann::json get_field(const Params& params, const BoolField& f) {
  return params.*f.member;
}
template <typename Enum>
nlohmann::json get_field(const Params& params, const EnumField<Enum>& f) {
  return std::string(enum_name(params.*f.member));
}

/// Range check of a value already in a Params (which code may have set directly).
std::string check_field(const Params& params, const DoubleField& f, std::string_view allowed) {
  const double v = params.*f.member;
  if (!in_range(f, v)) return out_of_range_problem(number_text(v), allowed);
  return {};
}
std::string check_field(const Params& params, const IntField& f, std::string_view allowed) {
  const int v = params.*f.member;
  if (v < f.lo || v > f.hi) return out_of_range_problem(std::to_string(v), allowed);
  return {};
}
std::string check_field(const Params&, const BoolField&, std::string_view) {
  return {};
}
template <typename Enum>
std::string check_field(const Params& params, const EnumField<Enum>& f, std::string_view) {
  if (enum_name(params.*f.member) == "?") return "invalid enum value";
  return {};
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
  }
  return params;
}

std::optional<Preset> parse_preset(std::string_view name) {
  if (name == "safe") return Preset::safe;
  if (name == "paper") return Preset::paper;
  return std::nullopt;
}

std::string_view preset_name(Preset preset) {
  return preset == Preset::paper ? "paper" : "safe";
}

std::string_view partial_coordination_name(PartialCoordination p) {
  return enum_name(p);
}

std::string_view on_violation_name(OnViolation v) {
  return enum_name(v);
}

std::string_view approach_profile_name(ApproachProfile v) {
  return enum_name(v);
}

std::string_view rest_turn_name(RestTurn v) {
  return enum_name(v);
}

std::span<const ParamInfo> param_table() {
  return kInfos;
}

std::string apply_param(Params& params, std::string_view name, const nlohmann::json& value) {
  for (const ParamDescriptor& d : kDescriptors) {
    if (d.info.name == name) {
      return std::visit(
          [&](const auto& field) { return set_field(params, field, d.info.allowed, value); },
          d.field);
    }
  }
  return unknown_name_message(name);
}

std::string check_params(const Params& params) {
  for (const ParamDescriptor& d : kDescriptors) {
    const std::string problem = std::visit(
        [&](const auto& field) { return check_field(params, field, d.info.allowed); }, d.field);
    if (!problem.empty()) return std::string(d.info.name) + ": " + problem;
  }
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
  for (const ParamDescriptor& d : kDescriptors) {
    if (planner && !d.info.planner.empty() && d.info.planner != *planner) continue;
    out[std::string(d.info.name)] =
        std::visit([&](const auto& field) { return get_field(params, field); }, d.field);
  }
  return out;
}

}  // namespace multinav
