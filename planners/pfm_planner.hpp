// Approach 2: the Ge-Cui potential field (SPEC section 6). Attraction to the goal, Ge-Cui repulsion
// (n = 2) from every robot within rho0 at its predicted closest-approach position; heading along
// the resultant force, acceleration proportional to its magnitude.
#pragma once

#include "planners/planner.hpp"

namespace multinav {

/// The potential field's forces at robot position q (exposed for tests and plots).
struct PfmForces {
  Vec2 attraction = Vec2::Zero();
  Vec2 repulsion_away = Vec2::Zero();     ///< F_rep1, along obstacle -> robot
  Vec2 repulsion_to_goal = Vec2::Zero();  ///< F_rep2, along robot -> goal
  Vec2 total() const { return attraction + repulsion_away + repulsion_to_goal; }
};

/// U_att + U_rep at q for one obstacle at q_obs (for the finite-difference test).
double pfm_potential(const Vec2& q, const Vec2& goal, const Vec2& q_obs, const Params& params);

/// -grad of pfm_potential, in closed form.
PfmForces pfm_forces(const Vec2& q, const Vec2& goal, const Vec2& q_obs, const Params& params);

class PfmPlanner final : public Planner {
 public:
  std::string_view name() const override { return "pfm"; }
  PlanCommand plan(const PlanRequest& request) const override;
};

}  // namespace multinav
