// Tests only: the motions, bounds and network mappings with the fleet's default model (the
// parameters' radius_m, v_max, a_min, a_max, b_max), for tests of a uniform fleet written before
// robots had models of their own. Production code passes each robot's model.
#pragma once

#include <optional>
#include <span>

#include "coordination/route.hpp"
#include "engine/critical.hpp"
#include "engine/trajectory.hpp"
#include "planners/nn_network.hpp"

namespace multinav {

inline Trajectory make_segment(const RobotState& s, double target_heading, double accel,
                               double duration_s, const Params& params) {
  return make_segment(s, target_heading, accel, duration_s, default_robot_model(params), params);
}
inline Trajectory make_stop(const RobotState& s, double target_heading, double duration_s,
                            const Params& params) {
  return make_stop(s, target_heading, duration_s, default_robot_model(params), params);
}
inline Trajectory make_approach(const RobotState& s, const Vec2& goal, const Params& params) {
  return make_approach(s, goal, default_robot_model(params), params);
}
inline double straight_line_time(double distance, double v0, const Params& params) {
  return straight_line_time(distance, v0, default_robot_model(params));
}
inline bool leaves_arena(const Trajectory& path, const Params& params, const Arena& arena,
                         double gap_m) {
  return leaves_arena(path, default_robot_model(params), params, arena, gap_m);
}
inline bool in_approach_range(double goal_distance, double speed, const Params& params) {
  return in_approach_range(goal_distance, speed, default_robot_model(params), params);
}
inline double neighbor_radius(const Params& params) {
  const RobotModel m = default_robot_model(params);
  return neighbor_radius(params, FleetBounds{m.radius_m, m.v_max});
}
inline double closeness_range_m(const Params& params) {
  return closeness_range_m(default_robot_model(params), params);
}
inline NnInputs encode_inputs(double distance_m, double angle_rad, const Params& params) {
  return encode_inputs(distance_m, angle_rad, default_robot_model(params), params);
}
inline PlanCommand decode_outputs(const std::array<double, 2>& outputs, double turn_sign,
                                  const Params& params) {
  return decode_outputs(outputs, turn_sign, default_robot_model(params), params);
}
inline PlanCommand network_decision(const Network& net, double distance_m, double angle_rad,
                                    const Params& params) {
  return network_decision(net, distance_m, angle_rad, default_robot_model(params), params);
}
inline std::optional<Route> find_route(const Vec2& from, const Vec2& goal,
                                       std::span<const RouteObstacle> obstacles,
                                       const Params& params, const Arena& arena,
                                       RouteBuffers& buffers) {
  return find_route(from, goal, obstacles, default_robot_model(params), arena, buffers);
}

}  // namespace multinav
