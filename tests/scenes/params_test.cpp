#include "scenes/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scenes/foundation/file_io.hpp"
#include "tests/generated_docs.hpp"

namespace multinav {
namespace {

using nlohmann::json;

bool contains(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

TEST(Presets, SafeIsTheStructDefaults) {
  EXPECT_EQ(params_to_json(preset_params(Preset::safe)), params_to_json(Params{}));
  const Params safe = preset_params(Preset::safe);
  EXPECT_EQ(safe.dt_s, 2.0);
  EXPECT_EQ(safe.horizon_s, 8.0);
  EXPECT_EQ(safe.partial_coordination, PartialCoordination::scored);
  EXPECT_EQ(safe.rounds, 10);
  EXPECT_EQ(safe.approach_profile, ApproachProfile::fastest);
  EXPECT_EQ(safe.rest_turn, RestTurn::arc);
  EXPECT_EQ(safe.path_clearance_m, 1.3);
  EXPECT_EQ(safe.on_violation, OnViolation::turn_in_place);
  EXPECT_TRUE(safe.approach_sees_others);
  EXPECT_TRUE(safe.yield_to_parked);
  EXPECT_TRUE(safe.escapes_compete);
  EXPECT_EQ(safe.parked_clearance_m, 2.0);
}

TEST(Presets, PaperChangesExactlyTheDocumentedFields) {
  const Params paper = preset_params(Preset::paper);
  EXPECT_EQ(paper.dt_s, 16.0);
  EXPECT_EQ(paper.horizon_s, 16.0);
  EXPECT_EQ(paper.partial_coordination, PartialCoordination::tangent);
  EXPECT_EQ(paper.rounds, 1);
  EXPECT_EQ(paper.on_violation, OnViolation::stop);
  EXPECT_FALSE(paper.approach_sees_others);
  EXPECT_FALSE(paper.yield_to_parked);
  EXPECT_EQ(paper.approach_profile, ApproachProfile::uniform);
  EXPECT_EQ(paper.rest_turn, RestTurn::in_place);
  EXPECT_EQ(paper.path_clearance_m, paper.d_min_m);
  EXPECT_EQ(paper.route_clearance_m, 0.0);
  EXPECT_EQ(paper.blocked_after_s, 0.0);

  const json safe_json = params_to_json(preset_params(Preset::safe));
  const json paper_json = params_to_json(paper);
  const std::set<std::string> expected_changes{"dt_s",
                                               "horizon_s",
                                               "partial_coordination",
                                               "rounds",
                                               "on_violation",
                                               "approach_sees_others",
                                               "yield_to_parked",
                                               "approach_profile",
                                               "rest_turn",
                                               "path_clearance_m",
                                               "route_clearance_m",
                                               "blocked_after_s"};
  std::set<std::string> changes;
  for (const auto& [key, value] : safe_json.items()) {
    if (paper_json.at(key) != value) changes.insert(key);
  }
  EXPECT_EQ(changes, expected_changes);
}

TEST(Presets, BothPresetsAreConsistent) {
  EXPECT_EQ(check_params(preset_params(Preset::safe)), "");
  EXPECT_EQ(check_params(preset_params(Preset::paper)), "");
}

TEST(Presets, ParseAndName) {
  EXPECT_EQ(parse_preset("safe"), Preset::safe);
  EXPECT_EQ(parse_preset("paper"), Preset::paper);
  EXPECT_EQ(parse_preset("Safe"), std::nullopt);
  EXPECT_EQ(parse_preset(""), std::nullopt);
  EXPECT_EQ(preset_name(Preset::safe), "safe");
  EXPECT_EQ(preset_name(Preset::paper), "paper");
  EXPECT_EQ(partial_coordination_name(PartialCoordination::tangent), "tangent");
  EXPECT_EQ(partial_coordination_name(PartialCoordination::sampled), "sampled");
  EXPECT_EQ(on_violation_name(OnViolation::stop), "stop");
  EXPECT_EQ(on_violation_name(OnViolation::turn_in_place), "turn_in_place");
}

TEST(ParamTable, ListsEveryFieldInOrder) {
  const std::vector<std::string> expected{"dt_s",
                                          "horizon_s",
                                          "time_limit_s",
                                          "physics_hz",
                                          "velocity_iterations",
                                          "position_iterations",
                                          "radius_m",
                                          "d_min_m",
                                          "a_min",
                                          "a_max",
                                          "v_max",
                                          "theta_max_deg",
                                          "omega_max_deg_s",
                                          "b_max",
                                          "approach_min_speed",
                                          "approach_profile",
                                          "rest_turn",
                                          "partial_coordination",
                                          "rounds",
                                          "on_violation",
                                          "parked_clearance_m",
                                          "path_clearance_m",
                                          "squeeze_clearance_m",
                                          "route_clearance_m",
                                          "blocked_after_s",
                                          "approach_sees_others",
                                          "yield_to_parked",
                                          "hysteresis_s",
                                          "keep_right_s",
                                          "escapes_compete",
                                          "sample_step_deg",
                                          "check_step_s",
                                          "pfm_xi",
                                          "pfm_rho0_m",
                                          "pfm_eta",
                                          "pfm_k",
                                          "pfm_dead_ahead_deg",
                                          "oracle_deviation_step_deg",
                                          "oracle_accel_steps",
                                          "orca_time_horizon_s",
                                          "orca_obstacle_time_horizon_s",
                                          "orca_neighbor_dist_m",
                                          "orca_max_neighbors",
                                          "orca_radius_margin_m",
                                          "orca_perturbation_speed"};
  std::vector<std::string> names;
  for (const ParamInfo& info : param_table()) {
    names.emplace_back(info.name);
    EXPECT_FALSE(info.allowed.empty()) << info.name;
    EXPECT_FALSE(info.doc.empty()) << info.name;
    EXPECT_EQ(info.doc.find('\n'), std::string_view::npos) << info.name;
  }
  EXPECT_EQ(names, expected)
      << "a parameter was added, removed or moved: update this list, and regenerate the table in "
         "docs/scene-format.md by running this test with MULTINAV_UPDATE_GENERATED_FILES=1";
}

TEST(ParamTable, UnitsMatchTheNames) {
  for (const ParamInfo& info : param_table()) {
    const std::string name(info.name);
    std::string_view expected;
    if (name.ends_with("_deg")) expected = "deg";
    if (name.ends_with("_deg_s")) expected = "deg/s";
    if (name.ends_with("_m")) expected = "m";
    if (name.ends_with("_s") && !name.ends_with("_deg_s")) expected = "s";
    if (!expected.empty()) {
      EXPECT_EQ(info.unit, expected) << name;
    }
  }
}

TEST(ParamsToJson, ContainsEveryTableEntryAndNothingElse) {
  const json j = params_to_json(Params{});
  EXPECT_EQ(j.size(), param_table().size());
  for (const ParamInfo& info : param_table()) {
    EXPECT_TRUE(j.contains(std::string(info.name))) << info.name;
  }
  EXPECT_EQ(j.at("dt_s"), 2.0);
  EXPECT_EQ(j.at("rounds"), 10);
  EXPECT_EQ(j.at("partial_coordination"), "scored");
  EXPECT_EQ(j.at("on_violation"), "turn_in_place");
  EXPECT_EQ(j.at("yield_to_parked"), true);
}

TEST(ParamsToJson, EveryValueReadsBackThroughApplyParam) {
  // Start from non-default values so a getter/setter mix-up between fields shows.
  Params source = preset_params(Preset::paper);
  source.radius_m = 0.4;
  source.pfm_k = 0.007;
  source.velocity_iterations = 9;
  const json j = params_to_json(source);
  Params target;
  for (const auto& [key, value] : j.items()) {
    EXPECT_EQ(apply_param(target, key, value), "") << key;
  }
  EXPECT_EQ(params_to_json(target), j);
}

TEST(ApplyParam, SetsValuesOfEveryKind) {
  Params p;
  EXPECT_EQ(apply_param(p, "dt_s", 4), "");  // an integer is a fine number
  EXPECT_EQ(p.dt_s, 4.0);
  EXPECT_EQ(apply_param(p, "d_min_m", 2.5), "");
  EXPECT_EQ(p.d_min_m, 2.5);
  EXPECT_EQ(apply_param(p, "rounds", 7), "");
  EXPECT_EQ(p.rounds, 7);
  EXPECT_EQ(apply_param(p, "yield_to_parked", false), "");
  EXPECT_FALSE(p.yield_to_parked);
  EXPECT_EQ(apply_param(p, "partial_coordination", "tangent"), "");
  EXPECT_EQ(p.partial_coordination, PartialCoordination::tangent);
  EXPECT_EQ(apply_param(p, "on_violation", "stop"), "");
  EXPECT_EQ(p.on_violation, OnViolation::stop);
}

TEST(ApplyParam, UnknownNameSuggestsTheClosest) {
  Params p;
  const std::string typo = apply_param(p, "dt", 2);
  EXPECT_TRUE(contains(typo, "unknown")) << typo;
  EXPECT_TRUE(contains(typo, "\"dt_s\"")) << typo;
  const std::string radius = apply_param(p, "radius", 0.5);
  EXPECT_TRUE(contains(radius, "\"radius_m\"")) << radius;
  const std::string misspelt = apply_param(p, "pfm_rho_m", 0.5);
  EXPECT_TRUE(contains(misspelt, "\"pfm_rho0_m\"")) << misspelt;
  const std::string unrelated = apply_param(p, "colour_of_the_sky", 1);
  EXPECT_TRUE(contains(unrelated, "unknown")) << unrelated;
  EXPECT_FALSE(contains(unrelated, "did you mean")) << unrelated;
  EXPECT_EQ(params_to_json(p), params_to_json(Params{}));  // nothing changed
}

TEST(ApplyParam, WrongTypesAreRejectedAndLeaveTheValue) {
  struct Case {
    const char* name;
    json value;
    const char* expected;
  };
  const std::vector<Case> cases{
      {"dt_s", "2", "number"},
      {"dt_s", true, "number"},
      {"dt_s", nullptr, "number"},
      {"dt_s", json::array({2}), "number"},
      {"rounds", 2.5, "integer"},
      {"rounds", 2.0, "integer"},
      {"rounds", "2", "integer"},
      {"yield_to_parked", 1, "true or false"},
      {"yield_to_parked", "true", "true or false"},
      {"partial_coordination", 1, "string"},
      {"partial_coordination", "Tangent", "tangent"},
      {"on_violation", "turn-in-place", "turn_in_place"},
  };
  for (const Case& c : cases) {
    Params p;
    const std::string message = apply_param(p, c.name, c.value);
    EXPECT_TRUE(contains(message, c.expected))
        << c.name << " = " << c.value.dump() << ": " << message;
    EXPECT_EQ(params_to_json(p), params_to_json(Params{})) << c.name;
  }
}

TEST(ApplyParam, NonFiniteIsRejected) {
  Params p;
  const std::string nan = apply_param(p, "v_max", std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(contains(nan, "finite")) << nan;
  const std::string inf = apply_param(p, "time_limit_s", std::numeric_limits<double>::infinity());
  EXPECT_TRUE(contains(inf, "finite")) << inf;
  EXPECT_EQ(p.v_max, 0.3);
}

TEST(ApplyParam, OutOfRangeNamesTheRange) {
  Params p;
  const std::string low = apply_param(p, "dt_s", 0.05);
  EXPECT_TRUE(contains(low, "range")) << low;
  EXPECT_TRUE(contains(low, "[0.1, 120]")) << low;
  const std::string open = apply_param(p, "a_max", 0);
  EXPECT_TRUE(contains(open, "(0, 10]")) << open;
  const std::string rounds = apply_param(p, "rounds", 11);
  EXPECT_TRUE(contains(rounds, "[1, 10]")) << rounds;
  const std::string negative = apply_param(p, "rounds", -3);
  EXPECT_TRUE(contains(negative, "-3")) << negative;
  const std::string huge = apply_param(p, "rounds", std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(contains(huge, "range")) << huge;
  EXPECT_EQ(p.rounds, 10);
  EXPECT_EQ(p.dt_s, 2.0);
}

/// Reads "[lo, hi]", "(lo, hi]" ... from a table row; nullopt for names of other fields.
std::optional<double> bound(std::string_view text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(std::string(text), &used);
    return used == text.size() ? std::optional<double>(v) : std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The documented ranges and the checked ones come from the same table row but are written
// separately; this keeps them in step, for every numeric parameter.
TEST(ApplyParam, DocumentedRangesAreTheCheckedRanges) {
  const json defaults = params_to_json(Params{});
  int checked = 0;
  for (const ParamInfo& info : param_table()) {
    const std::string allowed(info.allowed);
    if (allowed.front() != '[' && allowed.front() != '(') continue;
    const std::string name(info.name);
    const bool is_int = defaults.at(name).is_number_integer();
    const std::size_t comma = allowed.find(", ");
    ASSERT_NE(comma, std::string::npos) << name;
    const bool lo_open = allowed.front() == '(';
    const bool hi_open = allowed.back() == ')';
    const auto lo = bound(std::string_view(allowed).substr(1, comma - 1));
    const auto hi = bound(std::string_view(allowed).substr(comma + 2, allowed.size() - comma - 3));
    ASSERT_TRUE(lo.has_value()) << name << " " << allowed;
    const double step = is_int ? 1.0 : std::max(1e-9, std::abs(*lo) * 1e-9);
    auto value = [&](double v) { return is_int ? json(static_cast<long long>(v)) : json(v); };
    Params p;
    EXPECT_EQ(apply_param(p, name, value(*lo)).empty(), !lo_open) << name << " at " << *lo;
    EXPECT_FALSE(apply_param(p, name, value(*lo - step)).empty()) << name << " below " << *lo;
    if (hi) {  // "[0, a_max]": the relation is check_params' job
      const double hstep = is_int ? 1.0 : std::max(1e-9, std::abs(*hi) * 1e-9);
      EXPECT_EQ(apply_param(p, name, value(*hi)).empty(), !hi_open) << name << " at " << *hi;
      EXPECT_FALSE(apply_param(p, name, value(*hi + hstep)).empty()) << name << " above " << *hi;
    }
    ++checked;
  }
  // Every parameter but the 4 enums and the 3 booleans.
  EXPECT_EQ(checked, static_cast<int>(param_table().size()) - 7);
}

TEST(CheckParams, Relations) {
  Params p;
  p.a_min = 0.06;
  const std::string accel = check_params(p);
  EXPECT_TRUE(contains(accel, "a_min") && contains(accel, "a_max")) << accel;

  p = Params{};
  p.approach_min_speed = 0.4;
  const std::string approach = check_params(p);
  EXPECT_TRUE(contains(approach, "approach_min_speed") && contains(approach, "v_max")) << approach;

  p = Params{};
  p.d_min_m = 1.0;  // == 2 * radius: not enough
  const std::string dmin = check_params(p);
  EXPECT_TRUE(contains(dmin, "d_min_m") && contains(dmin, "radius_m")) << dmin;

  p = Params{};
  p.horizon_s = 1.0;  // shorter than dt_s is allowed
  EXPECT_EQ(check_params(p), "");
  p.a_min = p.a_max;  // equal is allowed
  EXPECT_EQ(check_params(p), "");
}

TEST(CheckParams, RangesOfValuesSetInCode) {
  Params p;
  p.dt_s = 0.0;
  const std::string dt = check_params(p);
  EXPECT_TRUE(contains(dt, "dt_s") && contains(dt, "range")) << dt;
  p = Params{};
  p.rounds = 0;
  EXPECT_TRUE(contains(check_params(p), "rounds"));
  p = Params{};
  p.physics_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(check_params(p), "physics_hz"));
}

/// The parameter table of docs/scene-format.md, as generated from param_table().
std::string markdown_param_table() {
  const json safe = params_to_json(preset_params(Preset::safe));
  const json paper = params_to_json(preset_params(Preset::paper));
  auto cell = [](std::string_view text) {
    std::string out;
    for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string table =
      "| name | unit | allowed | safe | paper | meaning |\n|---|---|---|---|---|---|\n";
  for (const ParamInfo& info : param_table()) {
    const std::string name(info.name);
    table += "| `" + name + "` | " + cell(info.unit) + " | " + cell(info.allowed) + " | " +
             safe.at(name).dump() + " | " + paper.at(name).dump() + " | " + cell(info.doc) + " |\n";
  }
  return table;
}

// Set MULTINAV_UPDATE_GENERATED_FILES=1 to rewrite the table after changing the parameter table.
TEST(ParamTable, SceneFormatDocumentListsIt) {
  test::expect_generated_section("docs/scene-format.md", "params-table", markdown_param_table());
}

TEST(Params, DerivedValues) {
  Params p;
  EXPECT_DOUBLE_EQ(p.theta_max_rad(), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(p.omega_max_rad_s(), std::numbers::pi / 4);
  EXPECT_EQ(p.substeps_per_interval(), 120);
  p.dt_s = 16;
  EXPECT_EQ(p.substeps_per_interval(), 960);
  p.dt_s = 0.1;  // 0.1 * 60 is 6.000000000000001 in doubles
  EXPECT_EQ(p.substeps_per_interval(), 6);
  p.dt_s = 0.25;
  p.physics_hz = 50;
  EXPECT_EQ(p.substeps_per_interval(), 13);
}

}  // namespace
}  // namespace multinav
