#include "planners/pfm_planner.hpp"

#include <algorithm>
#include <cmath>

#include "engine/critical.hpp"

namespace multinav {
namespace {

// Repulsion of one obstacle at q_obs (zero beyond rho0 or at the obstacle itself).
void add_repulsion(const Vec2& q, const Vec2& goal, const Vec2& q_obs, const Params& p,
                   PfmForces& f) {
  const Vec2 away = q - q_obs;
  const double rho = away.norm();
  if (!(rho < p.pfm_rho0_m) || rho <= 1e-9) return;
  const Vec2 to_goal = goal - q;
  const double rho_g = to_goal.norm();
  const Vec2 n_or = away / rho;
  const Vec2 n_rg = rho_g > 1e-12 ? Vec2(to_goal / rho_g) : Vec2::Zero();
  const double k = 1.0 / rho - 1.0 / p.pfm_rho0_m;
  f.repulsion_away += p.pfm_eta * k * rho_g * rho_g / (rho * rho) * n_or;
  f.repulsion_to_goal += p.pfm_eta * k * k * rho_g * n_rg;
}

}  // namespace

double pfm_potential(const Vec2& q, const Vec2& goal, const Vec2& q_obs, const Params& p) {
  const double rho_g2 = (goal - q).squaredNorm();
  double u = 0.5 * p.pfm_xi * rho_g2;
  const double rho = (q - q_obs).norm();
  if (rho < p.pfm_rho0_m) {
    const double k = 1.0 / rho - 1.0 / p.pfm_rho0_m;
    u += 0.5 * p.pfm_eta * k * k * rho_g2;
  }
  return u;
}

PfmForces pfm_forces(const Vec2& q, const Vec2& goal, const Vec2& q_obs, const Params& p) {
  PfmForces f;
  f.attraction = p.pfm_xi * (goal - q);  // xi * rho_g * n_RG
  add_repulsion(q, goal, q_obs, p, f);
  return f;
}

PlanCommand PfmPlanner::plan(const PlanRequest& request) const {
  const Params& p = request.params;
  const RobotView& self = request.robots[request.self];
  const Vec2 q = self.state.p;
  const double goal_heading = self.goal_heading();
  const double dead_ahead = deg_to_rad(p.pfm_dead_ahead_deg);

  PfmForces forces;
  // The field is built around the aim (the route's waypoint around parked robots, else the goal)
  // [ours]: with the goal itself in the repulsion, as Ge and Cui have it, more robots circled for
  // good (96-97.5 % of random scenes arrived instead of 98-99 %).
  forces.attraction = p.pfm_xi * (self.aim() - q);
  for (int j : request.neighbors) {
    const RobotView& other = request.robots[j];
    // The obstacle where it will be at the look-ahead's closest approach (SPEC 6).
    const ClosestApproach cpa =
        closest_approach(other.state.p - q, other.velocity() - self.velocity(), p.horizon_s);
    Vec2 q_obs = other.state.p + other.velocity() * cpa.t_star;
    // Straight ahead the field has no sideways component: pretend the obstacle sits at the edge
    // of the dead-ahead cone on the left, so the robot keeps to the right [ours].
    const Vec2 rel = q_obs - q;
    const double bearing = wrap_angle(heading_of(rel) - goal_heading);
    if (std::abs(bearing) < dead_ahead) {
      q_obs = q + rel.norm() * unit_vector(goal_heading + dead_ahead);
    }
    add_repulsion(q, self.aim(), q_obs, p, forces);
  }
  const Vec2 total = forces.total();
  const double theta_max = p.theta_max_rad();
  const double deviation =
      total.squaredNorm() > 0.0 ? wrap_angle(heading_of(total) - goal_heading) : 0.0;
  return {std::clamp(deviation, -theta_max, theta_max),
          std::clamp(p.pfm_k * total.norm(), self.model.a_min, self.model.a_max)};
}

}  // namespace multinav
