#include "coordination/partial_coordination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/critical.hpp"

namespace multinav {

double outside_amount(const Vec2& p, double radius, const Arena& arena) {
  // Box2D's edges carry a 0.01 m skin, so a disk exactly a radius from a wall already touches it;
  // plans keep a 5 cm gap.
  constexpr double kWallGap = 0.05;
  const double r = radius + kWallGap;
  return std::max({0.0, r - p.x(), r - p.y(), p.x() - (arena.w - r), p.y() - (arena.h - r)});
}

bool leaves_arena(const Trajectory& path, const Params& params, const Arena& arena) {
  const double r = params.radius_m;
  const double start_out = outside_amount(path.start().p, r, arena);
  const int steps = std::max(1, static_cast<int>(std::ceil(params.dt_s / params.check_step_s)));
  for (int k = 1; k <= steps; ++k) {
    const double t = params.dt_s * k / steps;
    if (outside_amount(path.state_at(t).p, r, arena) > start_out + 1e-9) return true;
  }
  return false;
}

CheckedPath checked_segment(const RobotView& robot, double heading, double accel,
                            const Params& params, const Arena& arena) {
  const RobotState& s = robot.state;
  const double max_turn = params.omega_max_rad_s() * params.dt_s;
  const double turn = wrap_angle(heading - s.heading);
  CheckedPath out;
  out.accel = accel;
  const bool stop_mode = params.on_violation == OnViolation::stop;
  auto stopped = [&](double turn_to) {
    out.path = make_stop(s, turn_to, params.horizon_s, params);
    out.heading = out.path.end().heading;
    out.violations = 1;
    return out;
  };
  double target = heading;
  if (std::abs(turn) > max_turn + 1e-9) {
    if (stop_mode) return stopped(s.heading);
    target = s.heading + (turn > 0.0 ? max_turn : -max_turn);
    out.violations = 1;
  }
  Trajectory path = make_segment(s, target, accel, params.horizon_s, params);
  if (!leaves_arena(path, params, arena)) {
    out.path = path;
    out.heading = wrap_angle(target);
    return out;
  }
  if (stop_mode) return stopped(s.heading);
  // Clip to the nearest heading (1 deg steps, within the turn limit) that stays inside.
  out.violations = 1;
  const double step = deg_to_rad(1.0);
  for (int k = 1; k <= 180; ++k) {
    for (double sign : {-1.0, 1.0}) {
      const double candidate = target + sign * k * step;
      if (std::abs(wrap_angle(candidate - s.heading)) > max_turn + 1e-9) continue;
      Trajectory p = make_segment(s, candidate, accel, params.horizon_s, params);
      if (!leaves_arena(p, params, arena)) {
        out.path = p;
        out.heading = wrap_angle(candidate);
        return out;
      }
    }
  }
  return stopped(robot.goal_heading());
}

void PathBook::reset(int robots, const Params& params) {
  step_ = params.check_step_s;
  count_ = static_cast<int>(std::floor(params.horizon_s / step_ + 1e-9)) + 1;
  points_.assign(static_cast<std::size_t>(robots) * count_, Vec2::Zero());
}

void PathBook::set(int i, const Trajectory& path) {
  Vec2* out = points_.data() + static_cast<std::size_t>(i) * count_;
  for (int k = 0; k < count_; ++k) out[k] = path.state_at(k * step_).p;
}

double required_clearance(const RobotView& self, const RobotView& other, const Params& params) {
  const double now = (other.state.p - self.state.p).norm();
  if (in_end_game(self, params) || in_end_game(other, params)) {
    // Near goals robots may have to pass closer than parked_clearance_m (a goal can lie next to
    // another robot's start); they may close in down to squeeze_clearance_m, no further [ours].
    const double wanted = params.parked_clearance_m;
    return now >= wanted ? wanted : std::min(now - 1e-6, params.squeeze_clearance_m);
  }
  return std::min(params.path_clearance_m, now - 1e-6);
}

double clearance_ratio(std::span<const Vec2> mine, std::span<const Vec2> theirs, double required) {
  if (required <= 0.0) return std::numeric_limits<double>::infinity();
  double worst2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < mine.size(); ++k) {
    worst2 = std::min(worst2, (mine[k] - theirs[k]).squaredNorm());
  }
  return std::sqrt(worst2) / required;
}

double tangent_heading(const RobotView& self, double accel, const RobotView& other,
                       const Vec2& other_velocity, const Params& params) {
  const double goal_heading = self.goal_heading();
  const double theta_max = params.theta_max_rad();
  auto clip = [&](double heading) {
    return goal_heading + std::clamp(wrap_angle(heading - goal_heading), -theta_max, theta_max);
  };
  const Vec2 r = other.state.p - self.state.p;
  const double dist = r.norm();
  if (dist <= params.d_min_m) return clip(heading_of(-r));
  const double speed = std::min(self.state.v + accel * params.dt_s, params.v_max);
  const double half_angle = std::asin(std::min(1.0, params.d_min_m / dist));
  double best = goal_heading;
  double best_dev = std::numeric_limits<double>::infinity();
  for (double sign : {-1.0, 1.0}) {
    // Relative velocity along the tangent t; own velocity s u = v_other + lambda t, |s u| = s.
    const Vec2 t = unit_vector(heading_of(r) + sign * half_angle);
    const double vt = other_velocity.dot(t);
    const double disc = vt * vt - other_velocity.squaredNorm() + speed * speed;
    double heading = heading_of(t);  // fallback: the tangent itself in the world frame
    if (disc >= 0.0) {
      const double lambda = -vt + std::sqrt(disc);
      if (lambda > 0.0) heading = heading_of(other_velocity + lambda * t);
    }
    const double dev = std::abs(wrap_angle(heading - goal_heading));
    if (dev < best_dev) {
      best_dev = dev;
      best = heading;
    }
  }
  return clip(best);
}

SampledChoice sampled_heading(const std::vector<RobotView>& robots, int self, double accel,
                              std::span<const int> neighbors, const PathBook& book,
                              const Params& params, const Arena& arena) {
  const RobotView& robot = robots[self];
  const double goal_heading = robot.goal_heading();
  const double step = deg_to_rad(params.sample_step_deg);
  const int steps = static_cast<int>(std::floor(params.theta_max_rad() / step + 1e-9));
  const double max_turn = params.omega_max_rad_s() * params.dt_s;
  std::vector<Vec2> samples(book.count());

  SampledChoice best;
  double best_ratio = -1.0;
  auto take = [&](const Trajectory& path, double heading, double path_accel) {
    best.path.path = path;
    best.path.heading = wrap_angle(heading);
    best.path.accel = path_accel;
  };
  // Ratio >= 1: keeps every clearance. The largest-clearance fallback only remembers candidates
  // that ask the full clearance of parked robots.
  auto evaluate = [&](const Trajectory& path, double heading, double path_accel, bool squeeze) {
    if (leaves_arena(path, params, arena)) return false;
    for (int k = 0; k < book.count(); ++k) samples[k] = path.state_at(k * book.step()).p;
    double ratio = std::numeric_limits<double>::infinity();
    for (int j : neighbors) {
      double req = required_clearance(robot, robots[j], params);
      if (squeeze && robots[j].phase == RobotPhase::parked) {
        req = std::min(req, params.squeeze_clearance_m);
      }
      ratio = std::min(ratio, clearance_ratio(samples, book.samples(j), req));
    }
    if (!squeeze && ratio > best_ratio) {
      best_ratio = ratio;
      take(path, heading, path_accel);
    }
    return ratio >= 1.0;
  };

  // Modes, in order: the planner's acceleration; half the current speed; the planner's
  // acceleration squeezing past parked robots at squeeze_clearance_m; and, before stopping,
  // headings beyond theta_max, to back out of a dead end [ours].
  const int escape_steps = static_cast<int>(std::floor(kPi / step + 1e-9));
  for (int mode = 0; mode < 4; ++mode) {
    const bool half_speed = mode == 1, squeeze = mode >= 2, escape = mode == 3;
    // Half of a standstill is stopping, which comes last.
    if (half_speed && robot.state.v < 1e-3) continue;
    for (int k = escape ? steps + 1 : 0; k <= (escape ? escape_steps : steps); ++k) {
      for (double sign : {-1.0, 1.0}) {
        if (k == 0 && sign > 0.0) continue;
        double heading = goal_heading + sign * k * step;
        const double turn = wrap_angle(heading - robot.state.heading);
        if (std::abs(turn) > max_turn + 1e-9) {
          // Escapes turn as far as the interval allows (a robot at rest turns in place).
          if (!escape) continue;
          heading = robot.state.heading + (turn > 0.0 ? max_turn : -max_turn);
        }
        const Trajectory path =
            half_speed ? make_segment_to_speed(robot.state, heading, 0.5 * robot.state.v,
                                               params.b_max, params.horizon_s, params)
                       : make_segment(robot.state, heading, accel, params.horizon_s, params);
        const double path_accel = half_speed ? 0.0 : accel;
        if (evaluate(path, heading, path_accel, squeeze)) {
          take(path, heading, path_accel);
          best.clear = true;
          return best;
        }
      }
    }
  }
  const Trajectory stop = make_stop(robot.state, robot.state.heading, params.horizon_s, params);
  best.clear = evaluate(stop, robot.state.heading, 0.0, false);
  if (best.clear || best_ratio < 0.0) take(stop, robot.state.heading, 0.0);
  return best;
}

}  // namespace multinav
