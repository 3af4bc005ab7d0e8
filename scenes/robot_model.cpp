#include "scenes/robot_model.hpp"

#include <nlohmann/json.hpp>

#include "scenes/scene.hpp"

namespace multinav {
namespace {

/// The model `overrides` give over `params`, and the first problem: the field's name (empty for a
/// relation between fields) and the message. Every limit and relation is the parameter table's
/// (scenes/params.cpp), so a robot's field obeys exactly what the parameter of its name obeys.
struct BuiltModel {
  RobotModel model;
  std::string field, problem;
};

BuiltModel build(const Params& params, const RobotModelOverrides& overrides) {
  BuiltModel out;
  Params own = params;
  for (const RobotModelField& f : kRobotModelFields) {
    const std::optional<double>& value = overrides.*f.override;
    if (!value) continue;
    if (std::string problem = apply_param(own, f.name, nlohmann::json(*value)); !problem.empty()) {
      out.field = f.name;
      out.problem = std::move(problem);
      return out;
    }
  }
  out.problem = check_params(own);
  out.model = default_robot_model(own);
  return out;
}

}  // namespace

RobotModel default_robot_model(const Params& params) {
  return {params.radius_m, params.v_max, params.a_min, params.a_max, params.b_max};
}

RobotModel robot_model(const Params& params, const RobotModelOverrides& overrides,
                       std::string& problem) {
  BuiltModel built = build(params, overrides);
  problem = built.field.empty() ? built.problem : built.field + ": " + built.problem;
  return built.model;
}

std::vector<RobotModel> robot_models(const Scene& scene, const Params& params,
                                     const std::string& source) {
  std::vector<RobotModel> models;
  models.reserve(scene.robots.size());
  const RobotModel fleet = default_robot_model(params);
  for (const RobotSpec& r : scene.robots) {
    if (r.model == RobotModelOverrides{}) {
      models.push_back(fleet);
      continue;
    }
    BuiltModel built = build(params, r.model);
    if (!built.problem.empty()) {
      const std::string where = "robot " + std::to_string(r.id);
      throw SceneError(source, built.field.empty() ? where : where + ": " + built.field,
                       built.problem);
    }
    models.push_back(built.model);
  }
  return models;
}

ClearanceMargins clearance_margins(const Params& params) {
  const RobotModel fleet = default_robot_model(params);
  ClearanceMargins m;
  m.path_default_m = params.path_clearance_m;
  m.squeeze_default_m = params.squeeze_clearance_m;
  m.parked_default_m = params.parked_clearance_m;
  m.route_default_m = params.route_clearance_m;
  m.default_contact_m = fleet.radius_m + fleet.radius_m;
  m.routing = params.route_clearance_m > 0.0;
  return m;
}

}  // namespace multinav
