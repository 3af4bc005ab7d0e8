// The linear programs of ORCA (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision
// avoidance", section 5.2): the velocity closest to a preferred one inside a speed disc and a set
// of half-planes, by a two-dimensional incremental randomised program (Seidel's method), and, when
// the half-planes leave nothing, the three-dimensional program that minimises the largest
// violation of the soft half-planes while keeping the hard ones (the arena's walls).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "scenes/foundation/geometry.hpp"

namespace multinav {

/// The permitted velocities {v : normal . (v - point) >= 0}; normal has unit length.
struct HalfPlane {
  Vec2 point = Vec2::Zero();
  Vec2 normal = Vec2(1.0, 0.0);
  /// By how much v lies outside (negative inside).
  double violation(const Vec2& v) const { return normal.dot(point - v); }
};

/// Reusable buffers, so that a decision allocates nothing once they have grown.
struct OrcaLpScratch {
  std::vector<int> order;
  std::vector<HalfPlane> projected;
  std::vector<int> identity;
};

struct OrcaLpResult {
  Vec2 velocity = Vec2::Zero();
  /// Whether every half-plane holds (the 2-D program succeeded).
  bool feasible = true;
  /// The largest violation of a soft half-plane by `velocity` (0 when feasible) [m/s].
  double max_violation = 0.0;
};

/// Solves ORCA's program: the velocity in the disc |v| <= max_speed that is closest to `preferred`
/// and satisfies every half-plane; when none does, the velocity in the disc that satisfies the
/// first `hard_count` half-planes (if those alone are feasible; else none is hard) and minimises
/// the largest violation of the rest. The half-planes are added in an order shuffled from `seed`
/// (expected linear time whatever the input order); the optimum does not depend on the order, the
/// result only up to rounding, and the same seed gives the same bits.
OrcaLpResult solve_orca_lp(std::span<const HalfPlane> planes, int hard_count, double max_speed,
                           const Vec2& preferred, std::uint64_t seed, OrcaLpScratch& scratch);

}  // namespace multinav
