// The Ge-Cui potential field: forces against a finite-difference gradient, behaviour in simple
// encounters (SPEC section 6), and the straight baseline.
#include "planners/pfm_planner.hpp"

#include <gtest/gtest.h>

#include "planners/straight_planner.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

TEST(PfmForces, AreMinusTheGradientOfThePotentials) {
  const Params p;
  Rng rng(3);
  int inside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 goal(rng.uniform(0, 20), rng.uniform(0, 20));
    const Vec2 obs(rng.uniform(0, 20), rng.uniform(0, 20));
    const Vec2 q = obs + rng.uniform(0.5, 8.0) * unit_vector(rng.uniform(-kPi, kPi));
    const double h = 1e-6;
    const Vec2 fd(-(pfm_potential(q + Vec2(h, 0), goal, obs, p) -
                    pfm_potential(q - Vec2(h, 0), goal, obs, p)) /
                      (2 * h),
                  -(pfm_potential(q + Vec2(0, h), goal, obs, p) -
                    pfm_potential(q - Vec2(0, h), goal, obs, p)) /
                      (2 * h));
    const PfmForces f = pfm_forces(q, goal, obs, p);
    if ((q - obs).norm() < p.pfm_rho0_m) ++inside;
    EXPECT_NEAR((f.total() - fd).norm(), 0.0, 1e-5 * std::max(1.0, fd.norm())) << trial;
  }
  EXPECT_GT(inside, 50);  // both branches of the potential are exercised
}

TEST(PfmForces, RepulsionVanishesBeyondRho0AndPointsAway) {
  const Params p;
  const Vec2 goal(15, 5), q(5, 5);
  EXPECT_EQ(pfm_forces(q, goal, Vec2(5, 5 + p.pfm_rho0_m + 0.1), p).repulsion_away, Vec2::Zero());
  const PfmForces f = pfm_forces(q, goal, Vec2(5, 7), p);
  EXPECT_LT(f.repulsion_away.y(), 0.0);     // obstacle above pushes down
  EXPECT_GT(f.repulsion_to_goal.x(), 0.0);  // F_rep2 points to the goal
}

struct Encounter {
  Snapshot robots;
  std::vector<int> neighbors{1};
};

Encounter encounter(const Vec2& other_pos, double other_heading) {
  Encounter e;
  RobotView self;
  self.id = 1;
  self.state = {Vec2(5, 10), 0.0, 0.3};
  self.goal = Vec2(15, 10);
  RobotView other;
  other.id = 2;
  other.state = {other_pos, other_heading, 0.3};
  other.goal = Vec2(0, 10);
  e.robots = {self, other};
  return e;
}

PlanCommand plan(const Encounter& e, const Params& p) {
  const Vec2 r = e.robots[1].state.p - e.robots[0].state.p;
  const PlanRequest req{p, e.robots, 0, 1, r.norm(), heading_of(r), e.neighbors, 0, {}};
  return PfmPlanner().plan(req);
}

TEST(PfmPlanner, TurnsAwayFromAnObstacleOnTheLeft) {
  const Params p;
  const PlanCommand cmd = plan(encounter(Vec2(8, 11), kPi), p);
  EXPECT_LT(cmd.deviation_rad, 0.0);  // obstacle left -> deviate clockwise
  EXPECT_GE(cmd.accel, p.a_min);
  EXPECT_LE(cmd.accel, p.a_max);
}

TEST(PfmPlanner, KeepsToTheRightWhenTheObstacleIsDeadAhead) {
  const Params p;
  const PlanCommand cmd = plan(encounter(Vec2(8.5, 10), kPi), p);
  EXPECT_LT(cmd.deviation_rad, 0.0);
  // A mirror-image left obstacle at the cone edge gives the same magnitude.
  const PlanCommand free = plan(encounter(Vec2(40, 40), kPi), p);
  EXPECT_NEAR(free.deviation_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(free.accel, p.a_max);  // 10 m from the goal, no obstacle: full acceleration
}

TEST(PfmPlanner, LargestDeviationIsAbout45DegAtDmin) {
  // SPEC 6: obstacle at d_min, goal 10 m away: the largest deviation over all bearings ~45 deg.
  const Params p;
  double largest = 0.0;
  for (double bearing = -85.0; bearing <= 85.0; bearing += 1.0) {
    Encounter e = encounter(Vec2(5, 10) + p.d_min_m * unit_vector(deg_to_rad(bearing)), 0.0);
    e.robots[1].state.v = 0.0;
    e.robots[0].state.v = 0.0;
    largest = std::max(largest, std::abs(plan(e, p).deviation_rad));
  }
  EXPECT_GT(rad_to_deg(largest), 35.0);
  EXPECT_LT(rad_to_deg(largest), 60.0);
}

TEST(StraightPlanner, AlwaysHeadsForTheGoalFlatOut) {
  const Params p;
  const Encounter e = encounter(Vec2(6, 10), kPi);
  const PlanRequest req{p, e.robots, 0, 1, 1.0, 0.0, e.neighbors, 0, {}};
  const PlanCommand cmd = StraightPlanner().plan(req);
  EXPECT_EQ(cmd.deviation_rad, 0.0);
  EXPECT_EQ(cmd.accel, p.a_max);
}

}  // namespace
}  // namespace multinav
