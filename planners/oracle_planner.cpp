#include "planners/oracle_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/trajectory.hpp"

namespace multinav {

namespace {

struct Candidate {
  int path = 0;  // index into the paths
  int k = 0;     // deviation index: deviation = k * step
  int m = 0;     // acceleration index: larger m = larger acceleration
  double bound = 0.0;
  int violates = -1;  // -1 not yet known, else 0 / 1
};

// The tie-breaking order of SPEC 5 as documented in the header: bound, |deviation|, clockwise
// first, larger acceleration.
bool before(const Candidate& x, const Candidate& y) {
  if (x.bound != y.bound) return x.bound < y.bound;
  if (std::abs(x.k) != std::abs(y.k)) return std::abs(x.k) < std::abs(y.k);
  if (x.k != y.k) return x.k < y.k;
  return x.m > y.m;
}

// The oracle's walls are the disk itself, with no gap (Arena::kPlanGapM): its rule as documented
// in the header, and the teacher's targets that the shipped network was trained on.
constexpr double kOracleWallGapM = 0.0;

}  // namespace

OracleResult oracle_decision(const RobotView& self, const RobotView& other, const Params& params,
                             const OracleOptions& options) {
  const double step = deg_to_rad(params.oracle_deviation_step_deg);
  const int kmax = static_cast<int>(std::floor(params.theta_max_rad() / step + 1e-9));
  const int msteps = std::max(1, params.oracle_accel_steps);
  const double dt = params.dt_s, horizon = params.horizon_s;
  const double length = std::max(horizon, dt);
  const double goal_line = self.goal_heading();
  const Arena& arena = options.arena;
  const bool walls = arena.known();
  const double turn_limit = params.omega_max_rad_s() * dt;

  // Clearance sample times over the look-ahead, visited coarse to fine (1/2, 1/4, ... of the
  // horizon first) so that a failing action is usually rejected after a few samples. t = 0 is
  // left out: its distance d0 never decides (feasibility asks for min(d_min, d0)).
  const int n = params.check_steps(horizon, 1e-9);
  std::vector<double> times;
  std::vector<Vec2> other_at;
  {
    std::vector<char> seen(n + 1, 0);
    std::vector<int> order{n};
    seen[n] = 1;
    seen[0] = 1;
    for (int stride = 1 << 20; stride >= 1; stride >>= 1) {
      for (int s = stride; s < n; s += stride) {
        if (!seen[s]) {
          seen[s] = 1;
          order.push_back(s);
        }
      }
    }
    const Vec2 ov = other.velocity();
    for (int s : order) {
      const double t = std::min(horizon, s * params.check_step_s);
      times.push_back(t);
      other_at.push_back(other.state.p + ov * t);
    }
  }
  const double d0 = (other.state.p - self.state.p).norm();
  const double need = std::min(params.d_min_m, d0);

  auto accel_of = [&](int m) {
    const RobotModel& own = self.model;
    return msteps == 1 ? own.a_max : own.a_min + (own.a_max - own.a_min) * m / (msteps - 1.0);
  };
  auto path_of = [&](const Candidate& c) {
    return make_segment(self.state, goal_line + c.k * step, accel_of(c.m), length, self.model,
                        params);
  };

  std::vector<Candidate> cands;
  std::vector<Trajectory> paths;
  cands.reserve(static_cast<std::size_t>(2 * kmax + 1) * msteps);
  paths.reserve(cands.capacity());
  for (int k = -kmax; k <= kmax; ++k) {
    const double heading = goal_line + k * step;
    const bool turn_violation =
        params.on_violation == OnViolation::stop &&
        std::abs(wrap_angle(heading - self.state.heading)) > turn_limit + 1e-9;
    for (int m = 0; m < msteps; ++m) {
      Candidate c;
      c.k = k;
      c.m = m;
      c.path = static_cast<int>(paths.size());
      paths.push_back(path_of(c));
      const RobotState end = paths.back().state_at(dt);
      // Along the route around parked robots when the robot has one [ours].
      c.bound = dt + straight_line_time(self.distance_to_go_m(end.p), end.v, self.model);
      if (turn_violation || !walls) c.violates = turn_violation ? 1 : 0;
      cands.push_back(c);
    }
  }
  std::sort(cands.begin(), cands.end(), before);

  auto violates = [&](Candidate& c, const Trajectory& path) {
    if (c.violates < 0)
      c.violates = leaves_arena(path, self.model, params, arena, kOracleWallGapM) ? 1 : 0;
    return c.violates == 1;
  };
  // Smallest distance over the samples, or some value <= stop_at as soon as one is reached.
  auto clearance = [&](const Trajectory& path, double stop_at) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < times.size(); ++s) {
      best = std::min(best, (path.state_at(times[s]).p - other_at[s]).norm());
      if (best <= stop_at) break;
    }
    return best;
  };
  auto result_of = [&](const Candidate& c, bool feasible, double clear) {
    OracleResult r;
    r.command.deviation_rad = c.k * step;
    r.command.accel = accel_of(c.m);
    r.feasible = feasible;
    r.clearance_m = clear;
    r.time_bound_s = c.bound;
    return r;
  };

  // Candidates are in preference order: the first feasible one is the answer.
  for (Candidate& c : cands) {
    if (c.violates == 1) continue;
    const Trajectory& path = paths[c.path];
    const double clear = clearance(path, std::nextafter(need, -1.0));
    if (clear >= need && !violates(c, path)) return result_of(c, true, clear);
  }
  // No feasible action: the largest clearance (earliest in order on ties), among actions without
  // violations if there are any. Branch and bound: a candidate is abandoned as soon as one sample
  // shows it cannot beat the best so far.
  for (bool allow_violations : {false, true}) {
    const Candidate* pick = nullptr;
    double pick_clear = -1.0;
    for (Candidate& c : cands) {
      if (!allow_violations && c.violates == 1) continue;
      const Trajectory& path = paths[c.path];
      const double clear = clearance(path, pick_clear);
      if (clear <= pick_clear) continue;
      if (!allow_violations && violates(c, path)) continue;
      pick = &c;
      pick_clear = clear;
    }
    if (pick != nullptr) return result_of(*pick, false, pick_clear);
  }
  return result_of(cands.front(), false, 0.0);  // unreachable: the grid is never empty
}

PlanCommand OraclePlanner::plan(const PlanRequest& request) const {
  return oracle_decision(request.robots[request.self], request.robots[request.critical],
                         request.params, options_)
      .command;
}

}  // namespace multinav
