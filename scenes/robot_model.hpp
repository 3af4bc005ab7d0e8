// A robot's own body and limits (issue 23): the plain definition every robot carries, like Box2D's
// body definitions, RVO2's per-agent radius and top speed, or Menge's agent profiles. A scene's
// robot may set any of these fields; what it leaves out comes from the parameters in force (the
// preset's radius_m, v_max, a_min, a_max, b_max, then the scene's "params"), which are therefore
// the fleet's default model. Models are built once, here, where the scene enters; everything else
// reads a robot's model, never these fields of Params.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/params.hpp"
#include "scenes/robot_body.hpp"

namespace multinav {

struct Scene;

/// The fields a scene's robot may set; unset ones come from the parameters in force.
struct RobotModelOverrides {
  std::optional<double> radius_m, v_max, a_min, a_max, b_max;

  bool operator==(const RobotModelOverrides&) const = default;
};

/// One field of the model: its key in scene and report files (the parameter of the same name
/// gives its unit, default and limits) and where it lives.
struct RobotModelField {
  std::string_view name;
  double RobotModel::*model;
  std::optional<double> RobotModelOverrides::*override;
};

/// Every field, in file order.
inline constexpr std::array<RobotModelField, 5> kRobotModelFields{{
    {"radius_m", &RobotModel::radius_m, &RobotModelOverrides::radius_m},
    {"v_max", &RobotModel::v_max, &RobotModelOverrides::v_max},
    {"a_min", &RobotModel::a_min, &RobotModelOverrides::a_min},
    {"a_max", &RobotModel::a_max, &RobotModelOverrides::a_max},
    {"b_max", &RobotModel::b_max, &RobotModelOverrides::b_max},
}};

/// The fleet's default model: the parameters' radius_m, v_max, a_min, a_max and b_max.
RobotModel default_robot_model(const Params& params);

/// A robot's model: `overrides` over the default model of `params`. Empty `problem` when valid,
/// else the first problem, naming the field ("v_max: -1 is out of range (0, 50]", "a_min (0.1)
/// must not exceed a_max (0.05)"): each value within its parameter's limits, a_min <= a_max,
/// approach_min_speed <= v_max, and d_min_m > 2 radius_m (so that every pair reacts before
/// contact).
RobotModel robot_model(const Params& params, const RobotModelOverrides& overrides,
                       std::string& problem);

/// Every robot's model, in scene order. Throws SceneError naming `source`, the robot and the
/// field when one is invalid.
std::vector<RobotModel> robot_models(const Scene& scene, const Params& params,
                                     const std::string& source);

/// The clearances of a pair: each rule of coordination keeps its centre distance as a margin over
/// r_i + r_j. The parameters path_clearance_m, squeeze_clearance_m, parked_clearance_m and
/// route_clearance_m are those distances for two robots of the fleet's default model, so a pair
/// of other sizes keeps the same room between its disks, and a pair of default robots keeps
/// exactly the parameter: the distance is computed as the parameter plus the pair's excess over
/// the default contact distance, which is exactly 0 for them (1.3, 1.2, 2.0 and 1.4 m at radius
/// 0.5) [ours].
struct ClearanceMargins {
  /// The parameters' centre distances for two robots of the default model [m].
  double path_default_m = 1.3;
  double squeeze_default_m = 1.2;
  double parked_default_m = 2.0;
  double route_default_m = 1.4;
  /// Contact distance of two robots of the default model, 2 radius_m [m].
  double default_contact_m = 1.0;
  /// Whether robots route around parked ones at all (route_clearance_m > 0).
  bool routing = true;

  double path(double r_a, double r_b) const { return path_default_m + excess(r_a, r_b); }
  double squeeze(double r_a, double r_b) const { return squeeze_default_m + excess(r_a, r_b); }
  double parked(double r_a, double r_b) const { return parked_default_m + excess(r_a, r_b); }
  double route(double r_a, double r_b) const { return route_default_m + excess(r_a, r_b); }
  /// The room parked rules keep between two disks [m] (parked_clearance_m - 2 radius_m).
  double parked_margin_m() const { return parked_default_m - default_contact_m; }

 private:
  double excess(double r_a, double r_b) const { return (r_a + r_b) - default_contact_m; }
};

ClearanceMargins clearance_margins(const Params& params);

}  // namespace multinav
