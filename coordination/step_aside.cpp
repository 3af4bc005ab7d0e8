#include "coordination/step_aside.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace multinav {

StepAside::StepAside(const Snapshot& robots) {
  homes_.reserve(robots.size());
  double largest = 0.0;
  for (const RobotView& r : robots) {
    homes_.push_back(r.goal);
    largest = std::max(largest, r.model.radius_m);
  }
  homes_grid_.build(homes_, 4.0 * largest + 1.0);
  best_m_.assign(robots.size(), std::numeric_limits<double>::infinity());
}

namespace {

// The part of robot m's straight line to its home that robot q's centre at `p` may block: within
// `clearance` of the line, ahead of m, no farther than d_min_m and the home (plus the
// clearance). Returns the signed offset from the line (+: left of m's direction) when blocked.
bool blocks(const RobotView& m, const Vec2& home, const Vec2& p, double clearance,
            const Params& params, double* offset) {
  const Vec2 to_home = home - m.state.p;
  const double length = to_home.norm();
  if (length < 1e-9) return false;
  const Vec2 u = to_home / length;
  const Vec2 r = p - m.state.p;
  const double ahead = r.dot(u);
  const double side = u.x() * r.y() - u.y() * r.x();
  if (ahead <= 0.0 || ahead > std::min(params.d_min_m, length + clearance)) return false;
  if (std::abs(side) >= clearance) return false;
  if (offset) *offset = side;
  return true;
}

}  // namespace

std::optional<Vec2> StepAside::side_point(const Snapshot& robots, int i, int m, double offset,
                                          double clearance, const Params& params,
                                          const Arena& arena) const {
  // Beside the blocked robot's line, on this robot's side of it first (on the right of the way
  // when it stands on the line), ever farther; inside the arena, and the pair's squeeze
  // clearance from every parked robot (a goal nearer to one would be parked against it) and from
  // every other robot's home.
  const RobotView& h = robots[i];
  const RobotView& mover = robots[m];
  const Vec2 u = (homes_[m] - mover.state.p).normalized();
  const Vec2 left(-u.y(), u.x());
  const double wall = 2.0 * h.model.radius_m;
  const ClearanceMargins margins = clearance_margins(params);
  const double side = offset > 1e-6 ? 1.0 : -1.0;
  for (int extra = 1; extra <= kStepAsideTries; ++extra) {
    for (double sign : {side, -side}) {
      const Vec2 raw = h.state.p + left * (sign * (clearance + extra * kStepAsideExtraM) - offset);
      const Vec2 p(std::clamp(raw.x(), wall, arena.w_m - wall),
                   std::clamp(raw.y(), wall, arena.h_m - wall));
      if (blocks(mover, homes_[m], p, clearance, params, nullptr)) continue;
      bool free = true;
      all_grid_.for_each_within(p, 2.0 * clearance, [&](int k) {
        const RobotView& q = robots[k];
        if (k == i || q.phase != RobotPhase::parked) return;
        if ((q.state.p - p).norm() < margins.squeeze(h.model.radius_m, q.model.radius_m)) {
          free = false;
        }
      });
      // Nor that near another robot's home, where it would be in the way once that one parks.
      homes_grid_.for_each_within(p, 2.0 * clearance, [&](int k) {
        if (k != i &&
            (homes_[k] - p).norm() < margins.squeeze(h.model.radius_m, robots[k].model.radius_m)) {
          free = false;
        }
      });
      if (free) return p;
    }
  }
  return std::nullopt;
}

void StepAside::update(Snapshot& robots, double elapsed_s, const Params& params,
                       const Arena& arena) {
  if (params.blocked_after_s <= 0.0) return;
  const int n = static_cast<int>(robots.size());
  for (int i = 0; i < n; ++i) {
    RobotView& r = robots[i];
    const double d = (homes_[i] - r.state.p).norm();
    if (at_home(i, r) || d < best_m_[i] - kProgressM) {
      best_m_[i] = d;
      r.stalled_s = 0.0;
    } else {
      r.stalled_s += elapsed_s;
    }
  }
  // A robot at rest on its goal has parked, although its approach may have been held for the last
  // millimetres by a neighbour closer than the path clearance (which the approach must not come
  // nearer to): it would otherwise stand there, not parked, for good.
  for (RobotView& r : robots) {
    if (r.phase != RobotPhase::parked && r.state.v < 1e-9 &&
        (r.goal - r.state.p).norm() < kParkedOnGoalM) {
      r.phase = RobotPhase::parked;
    }
  }
  // Moving robots bound for home (a robot stepping aside is not one that others make room for),
  // and which of them are blocked.
  movers_.clear();
  mover_points_.clear();
  blocked_.clear();
  bool any_blocked = false, any_away = false;
  for (int i = 0; i < n; ++i) {
    const RobotView& r = robots[i];
    if (r.goal != homes_[i]) any_away = true;
    if (r.phase == RobotPhase::parked || r.goal != homes_[i]) continue;
    movers_.push_back(i);
    mover_points_.push_back(r.state.p);
    const bool blocked = is_blocked(r, params);
    blocked_.push_back(blocked);
    any_blocked = any_blocked || blocked;
  }
  if (!any_blocked && !any_away) return;
  const ClearanceMargins margins = clearance_margins(params);
  double largest = 0.0;
  for (const RobotView& r : robots) largest = std::max(largest, r.model.radius_m);
  const double reach = params.d_min_m + margins.route(largest, largest);
  grid_.build(mover_points_, reach);
  all_points_.clear();
  for (const RobotView& r : robots) all_points_.push_back(r.state.p);
  all_grid_.build(all_points_, reach);
  next_goal_.resize(n);
  changes_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const RobotView& h = robots[i];
    const bool away = h.goal != homes_[i];
    if (!away && h.phase != RobotPhase::parked) continue;
    // The nearest blocked robot this one stands in the way of (ties: the lower index), and whether
    // any robot bound for home has this one's home in its way.
    int nearest = -1;
    double nearest_d2 = 0.0, nearest_offset = 0.0, nearest_clearance = 0.0;
    bool home_wanted = false;
    // Around its home, not where it stands: a robot away from home stands a clearance or more
    // off it, so a robot reach from its home can be farther than reach from it.
    if (away) {
      grid_.for_each_within(homes_[i], reach, [&](int k) {
        const int m = movers_[k];
        if (m == i) return;
        const RobotView& mover = robots[m];
        const double clearance = margins.route(mover.model.radius_m, h.model.radius_m);
        if (blocks(mover, homes_[m], homes_[i], clearance, params, nullptr)) home_wanted = true;
      });
    }
    grid_.for_each_within(h.state.p, reach, [&](int k) {
      const int m = movers_[k];
      if (m == i) return;
      const RobotView& mover = robots[m];
      const double clearance = margins.route(mover.model.radius_m, h.model.radius_m);
      if (h.phase != RobotPhase::parked || !blocked_[k]) return;
      double offset = 0.0;
      if (!blocks(mover, homes_[m], h.state.p, clearance, params, &offset)) return;
      const double d2 = (mover.state.p - h.state.p).squaredNorm();
      if (nearest < 0 || d2 < nearest_d2 || (d2 == nearest_d2 && m < nearest)) {
        nearest = m;
        nearest_d2 = d2;
        nearest_offset = offset;
        nearest_clearance = clearance;
      }
    });
    if (nearest >= 0) {
      if (const std::optional<Vec2> goal =
              side_point(robots, i, nearest, nearest_offset, nearest_clearance, params, arena)) {
        next_goal_[i] = *goal;
        changes_[i] = 1;
      }
    } else if (away && !home_wanted) {
      next_goal_[i] = homes_[i];
      changes_[i] = 1;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!changes_[i]) continue;
    RobotView& r = robots[i];
    r.goal = next_goal_[i];
    r.phase = RobotPhase::moving;
    r.stepping_aside = r.goal != homes_[i];
    if (r.goal == homes_[i]) {
      // Back on the way home: its progress counts afresh.
      best_m_[i] = (homes_[i] - r.state.p).norm();
      r.stalled_s = 0.0;
    }
  }
}

}  // namespace multinav
