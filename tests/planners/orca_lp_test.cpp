// ORCA's linear programs against brute force over a fine velocity grid.
#include "planners/orca_lp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

constexpr double kRadius = 1.0;
constexpr double kStep = 0.01;  // grid step [m/s]

struct Brute {
  /// Smallest |v - preferred| over grid points satisfying every plane (inf when none does).
  double best_feasible = std::numeric_limits<double>::infinity();
  /// Smallest |v - preferred| over grid points violating no plane by more than two steps.
  double best_relaxed = std::numeric_limits<double>::infinity();
  /// Smallest largest violation over grid points satisfying the hard planes.
  double min_max_violation = std::numeric_limits<double>::infinity();
};

/// Largest violation of planes [first, last) (last < 0: to the end) at v.
double max_violation(const std::vector<HalfPlane>& planes, int first, const Vec2& v,
                     int last = -1) {
  const std::size_t end = last < 0 ? planes.size() : static_cast<std::size_t>(last);
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = static_cast<std::size_t>(first); k < end; ++k) {
    worst = std::max(worst, planes[k].violation(v));
  }
  return worst;
}

Brute brute_force(const std::vector<HalfPlane>& planes, int hard, const Vec2& preferred) {
  Brute b;
  const int n = static_cast<int>(std::round(kRadius / kStep));
  for (int ix = -n; ix <= n; ++ix) {
    for (int iy = -n; iy <= n; ++iy) {
      const Vec2 v(ix * kStep, iy * kStep);
      if (v.squaredNorm() > kRadius * kRadius) continue;
      const double d = (v - preferred).norm();
      const double all = max_violation(planes, 0, v);
      if (all <= 0.0) b.best_feasible = std::min(b.best_feasible, d);
      if (all <= 2 * kStep) b.best_relaxed = std::min(b.best_relaxed, d);
      if (hard == 0 || max_violation(planes, 0, v, hard) <= 0.0) {
        b.min_max_violation = std::min(b.min_max_violation, max_violation(planes, hard, v));
      }
    }
  }
  return b;
}

std::vector<HalfPlane> random_planes(Rng& rng, int count) {
  std::vector<HalfPlane> planes;
  for (int k = 0; k < count; ++k) {
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 normal = unit_vector(a);
    // Offsets that make most small sets feasible and most large ones not.
    const double offset = rng.uniform(-0.9, 0.6);
    planes.push_back({normal * offset, normal});
  }
  return planes;
}

TEST(OrcaLp, MatchesBruteForceOnRandomSets) {
  Rng rng(20261215);
  int feasible = 0, infeasible = 0;
  OrcaLpScratch scratch;
  for (int trial = 0; trial < 2000; ++trial) {
    const int count = 1 + static_cast<int>(rng.below(10));
    const std::vector<HalfPlane> planes = random_planes(rng, count);
    const Vec2 preferred(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    const OrcaLpResult r = solve_orca_lp(planes, 0, kRadius, preferred, trial, scratch);
    const Brute b = brute_force(planes, 0, preferred);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_LE(r.velocity.norm(), kRadius + 1e-9);
    if (r.feasible) {
      ++feasible;
      EXPECT_LE(max_violation(planes, 0, r.velocity), 1e-9);
      const double d = (r.velocity - preferred).norm();
      // The optimum: no feasible grid point is closer, and the grid point nearest the LP's answer
      // (within 2 steps, inside the disc) violates by at most that much and is at most that much
      // farther away: a wrong answer on a wrong side fails one of the two.
      EXPECT_LE(d, b.best_feasible + 1e-9);
      EXPECT_LE(b.best_relaxed, d + 2 * kStep);
    } else {
      ++infeasible;
      EXPECT_EQ(b.best_feasible, std::numeric_limits<double>::infinity());
      EXPECT_GT(r.max_violation, 0.0);
      EXPECT_NEAR(r.max_violation, max_violation(planes, 0, r.velocity), 1e-12);
      EXPECT_LE(r.max_violation, b.min_max_violation + 1e-9);
      EXPECT_GE(r.max_violation, b.min_max_violation - 2 * kStep);
    }
  }
  // Both branches must have been exercised substantially.
  EXPECT_GT(feasible, 500);
  EXPECT_GT(infeasible, 300);
}

TEST(OrcaLp, InfeasibleKeepsHardPlanes) {
  Rng rng(7);
  OrcaLpScratch scratch;
  int checked = 0;
  for (int trial = 0; trial < 600; ++trial) {
    // Two hard planes, feasible with the disc by construction (offsets keep 0 inside).
    std::vector<HalfPlane> planes;
    for (int k = 0; k < 2; ++k) {
      const Vec2 n = unit_vector(rng.uniform(-kPi, kPi));
      planes.push_back({n * rng.uniform(-0.9, -0.1), n});
    }
    for (const HalfPlane& h : random_planes(rng, 3 + static_cast<int>(rng.below(8)))) {
      planes.push_back(h);
    }
    const Vec2 preferred(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    const OrcaLpResult r = solve_orca_lp(planes, 2, kRadius, preferred, trial, scratch);
    if (r.feasible) continue;
    ++checked;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Brute b = brute_force(planes, 2, preferred);
    EXPECT_LE(planes[0].violation(r.velocity), 1e-9);
    EXPECT_LE(planes[1].violation(r.velocity), 1e-9);
    EXPECT_LE(r.max_violation, b.min_max_violation + 1e-9);
    EXPECT_GE(r.max_violation, b.min_max_violation - 2 * kStep);
  }
  EXPECT_GT(checked, 100);
}

TEST(OrcaLp, SameSeedSameBitsAndOrderIndependentOptimum) {
  Rng rng(3);
  OrcaLpScratch scratch;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<HalfPlane> planes = random_planes(rng, 8);
    const Vec2 preferred(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    const OrcaLpResult a = solve_orca_lp(planes, 0, kRadius, preferred, 11, scratch);
    const OrcaLpResult b = solve_orca_lp(planes, 0, kRadius, preferred, 11, scratch);
    const OrcaLpResult c = solve_orca_lp(planes, 0, kRadius, preferred, 12, scratch);
    EXPECT_EQ(a.velocity.x(), b.velocity.x());
    EXPECT_EQ(a.velocity.y(), b.velocity.y());
    EXPECT_EQ(a.feasible, c.feasible);
    if (a.feasible) {
      EXPECT_NEAR((a.velocity - c.velocity).norm(), 0.0, 1e-9);
    } else {
      EXPECT_NEAR(a.max_violation, c.max_violation, 1e-9);
    }
  }
}

TEST(OrcaLp, NoPlanesGivesThePreferredVelocityClippedToTheDisc) {
  OrcaLpScratch scratch;
  const OrcaLpResult inside = solve_orca_lp({}, 0, 1.0, Vec2(0.3, 0.4), 1, scratch);
  EXPECT_EQ(inside.velocity, Vec2(0.3, 0.4));
  const OrcaLpResult outside = solve_orca_lp({}, 0, 1.0, Vec2(3.0, 4.0), 1, scratch);
  EXPECT_NEAR((outside.velocity - Vec2(0.6, 0.8)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace multinav
