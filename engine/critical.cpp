#include "engine/critical.hpp"

#include <algorithm>
#include <cmath>

#include "engine/trajectory.hpp"
#include "scenes/foundation/parallel.hpp"

namespace multinav {

ClosestApproach closest_approach(const Vec2& r, const Vec2& w, double horizon) {
  const double w2 = w.squaredNorm();
  double t = 0.0;
  if (w2 > 1e-18) t = std::clamp(-r.dot(w) / w2, 0.0, horizon);
  return {t, (r + w * t).norm()};
}

namespace {
void widen(FleetBounds& bounds, const RobotModel& m) {
  bounds.radius_m = std::max(bounds.radius_m, m.radius_m);
  bounds.v_max = std::max(bounds.v_max, m.v_max);
}
}  // namespace

FleetBounds fleet_bounds(const Snapshot& robots) {
  FleetBounds out;
  for (const RobotView& r : robots) widen(out, r.model);
  return out;
}

FleetBounds fleet_bounds(std::span<const RobotModel> models) {
  FleetBounds out;
  for (const RobotModel& m : models) widen(out, m);
  return out;
}

double neighbor_radius(const Params& params, const FleetBounds& fleet) {
  const double parked = clearance_margins(params).parked(fleet.radius_m, fleet.radius_m);
  const double reach = std::max({params.d_min_m, params.pfm_rho0_m, parked});
  // ORCA's neighbour distance (default 6 m, below the potential field's 6.4) only widens the
  // search when set beyond the other reaches.
  return std::max(reach + 2.0 * fleet.v_max * params.horizon_s, params.orca_neighbor_dist_m);
}

void find_neighbors(const Snapshot& robots, const Params& params, SpatialGrid& grid,
                    NeighborLists& out, ThreadPool* pool) {
  const int n = static_cast<int>(robots.size());
  std::vector<Vec2> positions(n);
  for (int i = 0; i < n; ++i) positions[i] = robots[i].state.p;
  const double radius = neighbor_radius(params, fleet_bounds(robots));
  grid.build(positions, radius);
  // Each robot's list on its own (in parallel with a pool), then joined in robot order: at 1000
  // robots the searches were a tenth of an interval's planning, on one thread.
  out.lists.resize(n);
  const auto search = [&](int i) {
    std::vector<int>& list = out.lists[i];
    list.clear();
    grid.for_each_within(positions[i], radius, [&](int j) {
      if (j != i) list.push_back(j);
    });
    // Cells are visited row by row; sort so the list is in index order whatever the grid shape.
    std::sort(list.begin(), list.end());
  };
  if (pool != nullptr) {
    pool->parallel_for(n, search);
  } else {
    for (int i = 0; i < n; ++i) search(i);
  }
  out.offsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    out.offsets[i + 1] = out.offsets[i] + static_cast<int>(out.lists[i].size());
  }
  out.indices.resize(static_cast<std::size_t>(out.offsets[n]));
  for (int i = 0; i < n; ++i) {
    std::copy(out.lists[i].begin(), out.lists[i].end(), out.indices.begin() + out.offsets[i]);
  }
}

bool in_end_game(const RobotView& robot, const Params& params) {
  return robot.phase != RobotPhase::moving ||
         in_approach_range(robot.goal_distance(), robot.state.v, robot.model, params);
}

double pair_clearance(bool either_in_end_game, const RobotView& self, const RobotView& other,
                      const Params& params) {
  return either_in_end_game
             ? clearance_margins(params).parked(self.model.radius_m, other.model.radius_m)
             : params.d_min_m;
}

double pair_clearance(const RobotView& self, const RobotView& other, const Params& params) {
  return pair_clearance(in_end_game(other, params) || in_end_game(self, params), self, other,
                        params);
}

namespace {

// What the critical test needs of `self` alone, computed once for all its neighbours (a sine,
// cosine and arctangent each; the same values as computed per pair).
struct SelfTerms {
  Vec2 goal_dir;
  Vec2 velocity;
  bool end_game;
  SelfTerms(const RobotView& self, const Params& params)
      : goal_dir(unit_vector(self.goal_heading())),
        velocity(self.velocity()),
        end_game(in_end_game(self, params)) {}
};

bool is_critical(const SelfTerms& terms, const RobotView& self, const RobotView& other,
                 const Params& params, ClosestApproach* approach) {
  const Vec2 r = other.state.p - self.state.p;
  // Only robots ahead, within 90 deg of the goal direction, can be critical [ours].
  if (r.dot(terms.goal_dir) < 0.0) return false;
  const Vec2 w = other.velocity() - terms.velocity;
  const ClosestApproach cpa = closest_approach(r, w, params.horizon_s);
  if (approach) *approach = cpa;
  return cpa.distance <
         pair_clearance(terms.end_game || in_end_game(other, params), self, other, params);
}

}  // namespace

bool is_critical(const RobotView& self, const RobotView& other, const Params& params,
                 ClosestApproach* approach) {
  return is_critical(SelfTerms(self, params), self, other, params, approach);
}

CriticalInfo most_critical(const Snapshot& robots, int i, std::span<const int> neighbors,
                           const Params& params) {
  CriticalInfo best;
  double best_d2 = 0.0;
  const RobotView& self = robots[i];
  const SelfTerms terms(self, params);
  for (int j : neighbors) {
    ClosestApproach cpa;
    if (!is_critical(terms, self, robots[j], params, &cpa)) continue;
    const double d2 = (robots[j].state.p - self.state.p).squaredNorm();
    if (best.critical < 0 || d2 < best_d2) {
      best.critical = j;
      best_d2 = d2;
      best.approach = cpa;
    }
  }
  if (best.critical >= 0) {
    const Vec2 r = robots[best.critical].state.p - self.state.p;
    best.distance_m = std::sqrt(best_d2);
    best.angle_rad = wrap_angle(heading_of(r) - self.goal_heading());
  }
  return best;
}

}  // namespace multinav
