#include "planners/orca_planner.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "engine/critical.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
HalfPlane orca_half_plane(const Vec2& relative_position, const Vec2& velocity_a,
                          const Vec2& velocity_b, double combined_radius, double tau, double dt,
                          double responsibility) {
  const Vec2& p = relative_position;
  const Vec2 x = velocity_a - velocity_b;  // relative velocity of A seen from B
  const double dist2 = p.squaredNorm();
  const double r = combined_radius, r2 = r * r;
  Vec2 u, n;
  if (dist2 > r2) {
    // The truncated cone: apex at 0, legs tangent to the disk D(p, r), cut off by D(p/tau, r/tau).
    const Vec2 w = x - p / tau;  // from the cut-off centre to x
    const double w2 = w.squaredNorm();
    const double wp = w.dot(p);
    if (wp < 0.0 && wp * wp > r2 * w2) {
      // x is nearest the cut-off circle: within the legs' angle of -p as seen from its centre.
      const double wl = std::sqrt(w2);
      n = w / wl;
      u = (r / tau - wl) * n;
    } else {
      // x is nearest a leg: the side of p that w points to decides which.
      const double leg = std::sqrt(dist2 - r2);
      Vec2 d;
      if (cross(p, w) > 0.0) {
        d = Vec2(p.x() * leg - p.y() * r, p.x() * r + p.y() * leg) / dist2;  // p turned left
        n = Vec2(-d.y(), d.x());
      } else {
        d = Vec2(p.x() * leg + p.y() * r, -p.x() * r + p.y() * leg) / dist2;  // p turned right
        n = Vec2(d.y(), -d.x());
      }
      u = x.dot(d) * d - x;
    }
  } else {
    // Already overlapping: leave the disk D(p/dt, r/dt), i.e. be apart by the next decision.
    const Vec2 w = x - p / dt;
    const double wl = w.norm();
    if (wl > 1e-12) {
      n = w / wl;
    } else if (dist2 > 1e-24) {
      n = -p / std::sqrt(dist2);
    } else {
      n = Vec2(1.0, 0.0);  // coincident centres: any direction separates them
    }
    u = (r / dt - wl) * n;
  }
  return {velocity_a + responsibility * u, n};
}

HalfPlane wall_half_plane(const Vec2& position, const Vec2& normal, double offset, double radius,
                          double tau, double dt) {
  // Free distance before the disk touches the wall; the disk may close it at most within tau.
  const double free = normal.dot(position) - offset - radius;
  const double least_speed_in = free > 0.0 ? -free / tau : -free / dt;
  return {normal * least_speed_in, normal};
}

Vec2 orca_preferred_velocity(const RobotView& robot) {
  // Towards the aim (the route's waypoint around parked robots, else the goal), at the speed
  // that can still stop at the end of the route [ours].
  const Vec2 to_aim = robot.aim() - robot.state.p;
  const double d = to_aim.norm();
  if (d < 1e-9) return Vec2::Zero();
  const double to_go = robot.distance_to_go_m(robot.state.p);
  const double speed = std::min(robot.model.v_max, std::sqrt(2.0 * robot.model.b_max * to_go));
  return to_aim / d * speed;
}

PlanCommand orca_command(const RobotView& robot, const Vec2& target, const Params& params) {
  const double dt = params.dt_s;
  const double heading = robot.state.heading;
  const double speed = target.norm();
  const double desired = speed > 1e-9 ? heading_of(target) : heading;
  const double goal = robot.goal_heading();
  const double theta_max = params.theta_max_rad();
  const double max_turn = params.omega_max_rad_s() * dt;
  // Deviations from the goal line: now, wanted, and reachable within one decision.
  const double now = wrap_angle(heading - goal);
  const double wanted = now + wrap_angle(desired - heading);
  const double lo = now - max_turn, hi = now + max_turn;
  double deviation = std::clamp(wanted, lo, hi);
  if (std::max(lo, -theta_max) <= std::min(hi, theta_max)) {
    deviation = std::clamp(deviation, std::max(lo, -theta_max), std::min(hi, theta_max));
  } else {
    // Outside the theta_max window and unable to get back into it within one decision: turn back
    // as fast as allowed (coordination then counts the violation).
    deviation = now > theta_max ? lo : hi;
  }
  // Of the target velocity, only the part along the new heading can be followed [ours].
  const double left = wrap_angle(desired - (goal + deviation));
  const double target_speed = speed * std::max(0.0, std::cos(left));
  const double accel =
      std::clamp((target_speed - robot.state.v) / dt, -robot.model.b_max, robot.model.a_max);
  return {deviation, accel};
}

Vec2 end_game_velocity(const RobotView& robot) {
  // Its final approach turns it onto the line to its goal at once and drives it there blindly
  // (engine/trajectory.hpp, make_approach): that, not its present heading, is where it goes.
  const Vec2 to_goal = robot.goal - robot.state.p;
  const double d = to_goal.norm();
  if (robot.phase == RobotPhase::parked || d < 1e-9) return robot.velocity();
  return to_goal / d * robot.state.v;
}

OrcaLpResult OrcaPlanner::velocity(const PlanRequest& request) const {
  const Params& p = request.params;
  const RobotView& self = request.robots[request.self];
  const Vec2 position = self.state.p;
  const Vec2 own = self.velocity();
  const double dt = p.dt_s;

  std::vector<HalfPlane> planes;
  planes.reserve(4 + std::min<std::size_t>(request.neighbors.size(),
                                           static_cast<std::size_t>(p.orca_max_neighbors)));
  // The walls first: they are the hard constraints of the fallback program.
  if (request.arena.known()) {
    // Coordination's gap, so that its checks do not clip ORCA's choices at the walls.
    const double r = self.model.radius_m + Arena::kPlanGapM;
    const double tau = p.orca_obstacle_time_horizon_s;
    const std::array<std::pair<Vec2, double>, 4> walls{{{Vec2(1.0, 0.0), 0.0},
                                                        {Vec2(-1.0, 0.0), -request.arena.w_m},
                                                        {Vec2(0.0, 1.0), 0.0},
                                                        {Vec2(0.0, -1.0), -request.arena.h_m}}};
    for (const auto& [normal, offset] : walls) {
      const HalfPlane h = wall_half_plane(position, normal, offset, r, tau, dt);
      // A wall that could not be reached at top speed within tau constrains nothing.
      if (h.normal.dot(h.point) > -self.model.v_max) planes.push_back(h);
    }
  }
  const int hard = static_cast<int>(planes.size());

  // The nearest orca_max_neighbors within orca_neighbor_dist_m (ties: lower index).
  std::vector<std::pair<double, int>> near;
  near.reserve(request.neighbors.size());
  const double range2 = p.orca_neighbor_dist_m * p.orca_neighbor_dist_m;
  for (int j : request.neighbors) {
    const double d2 = (request.robots[j].state.p - position).squaredNorm();
    if (d2 <= range2) near.emplace_back(d2, j);
  }
  const std::size_t keep =
      std::min(near.size(), static_cast<std::size_t>(std::max(0, p.orca_max_neighbors)));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end());
  for (std::size_t k = 0; k < keep; ++k) {
    const RobotView& other = request.robots[near[k].second];
    // The velocity obstacle of the pair: the sum of the two radii (RVO2's rule).
    const double combined = self.model.radius_m + other.model.radius_m + p.orca_radius_margin_m;
    // A robot parked, or braking along its committed final approach, does not react to us:
    // we take the whole avoidance [ours; the paper's agents all react].
    const bool end_game = in_end_game(other, p);
    const double share = end_game ? 1.0 : 0.5;
    planes.push_back(orca_half_plane(other.state.p - position, own,
                                     end_game ? end_game_velocity(other) : other.velocity(),
                                     combined, p.orca_time_horizon_s, dt, share));
  }

  const std::uint64_t seed = derive_seed(static_cast<std::uint64_t>(self.id),
                                         static_cast<std::uint64_t>(request.interval));
  Vec2 preferred = orca_preferred_velocity(self);
  if (p.orca_perturbation_speed > 0.0) {
    Rng rng(derive_seed(seed, 1));
    const double angle = rng.uniform(-kPi, kPi);
    preferred += rng.uniform01() * p.orca_perturbation_speed * unit_vector(angle);
  }
  OrcaLpScratch scratch;
  return solve_orca_lp(planes, hard, self.model.v_max, preferred, seed, scratch);
}

PlanCommand OrcaPlanner::plan(const PlanRequest& request) const {
  return orca_command(request.robots[request.self], velocity(request).velocity, request.params);
}

}  // namespace multinav
