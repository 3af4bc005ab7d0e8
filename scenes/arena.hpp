// The arena: a w x h rectangle with its lower-left corner at the origin and walls on all four
// sides, and the one rule for how far a disk is from those walls. Every module that asks "is this
// disk inside?" (coordination's path checks, the oracle, the training penalty, ORCA's wall
// half-planes, the executors) asks it here.
#pragma once

#include <algorithm>

#include "scenes/foundation/geometry.hpp"

namespace multinav {

struct Arena {
  /// Width and height [m]; 0 (either): unknown, no walls.
  double w_m = 0.0, h_m = 0.0;

  /// The gap plans keep from the walls on top of the radius [m]: Box2D's edges carry a 0.01 m
  /// skin, so a disk exactly a radius from a wall already touches it. Which caller uses which
  /// gap, and why:
  ///  - coordination (leaves_arena, sampled and scored checks) and ORCA's wall half-planes: this
  ///    gap, since their plans are what Box2D executes;
  ///  - the oracle: no gap (0), its documented rule is the disk itself leaving the arena;
  ///  - the training penalty: the start with this gap but the samples without it (see
  ///    decision_penalty in coordination/studies/training.cpp);
  ///  - the analytic executor's wall contacts: no gap, it reports real overlaps.
  static constexpr double kPlanGapM = 0.05;

  bool known() const { return w_m > 0.0 && h_m > 0.0; }

  /// How far a disk of radius radius_m + gap_m centred at p reaches past its nearest wall [m]:
  /// > 0 beyond it, <= 0 inside (then minus the free distance to the nearest wall).
  double past_walls_m(const Vec2& p, double radius_m, double gap_m) const {
    const double r = radius_m + gap_m;
    return std::max({r - p.x(), r - p.y(), p.x() - (w_m - r), p.y() - (h_m - r)});
  }

  /// The same, 0 inside: how far the disk sticks out of the arena [m].
  double outside_m(const Vec2& p, double radius_m, double gap_m) const {
    return std::max(0.0, past_walls_m(p, radius_m, gap_m));
  }

  /// Distance from the point p to its nearest wall [m] (negative outside).
  double wall_distance_m(const Vec2& p) const { return -past_walls_m(p, 0.0, 0.0); }

  /// The point of the arena nearest to p (p itself inside; on a wall outside).
  Vec2 nearest_inside(const Vec2& p) const {
    return Vec2(std::clamp(p.x(), 0.0, w_m), std::clamp(p.y(), 0.0, h_m));
  }
};

}  // namespace multinav
