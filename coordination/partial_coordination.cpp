#include "coordination/partial_coordination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>

#include "engine/critical.hpp"

namespace multinav {

double plan_length_s(const Params& params) {
  return std::max(params.horizon_s, params.dt_s);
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
    out.path = make_stop(s, turn_to, plan_length_s(params), params);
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
  Trajectory path = make_segment(s, target, accel, plan_length_s(params), params);
  if (!leaves_arena(path, params, arena, Arena::kPlanGapM)) {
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
      Trajectory p = make_segment(s, candidate, accel, plan_length_s(params), params);
      if (!leaves_arena(p, params, arena, Arena::kPlanGapM)) {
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
  const int count = static_cast<int>(std::floor(params.horizon_s / step_ + 1e-9)) + 1;
  points_.assign(static_cast<std::size_t>(robots) * count, Vec2::Zero());
  if (count == count_ && !order_.empty()) return;
  count_ = count;
  order_.clear();
  int stride = 1;
  while (stride < count - 1) stride *= 2;
  std::vector<char> seen(count, 0);
  for (; stride >= 1; stride /= 2) {
    for (int k = stride; k < count; k += stride) {
      if (!seen[k]) order_.push_back(k);
      seen[k] = 1;
    }
  }
  order_.push_back(0);
}

void PathBook::set(int i, const Trajectory& path) {
  Vec2* out = points_.data() + static_cast<std::size_t>(i) * count_;
  for (int k = 0; k < count_; ++k) out[k] = path.state_at(k * step_).p;
}

double required_clearance(const RobotView& self, const RobotView& other, const Params& params) {
  const double now = (other.state.p - self.state.p).norm();
  if (params.partial_coordination == PartialCoordination::scored) {
    // A parked robot does not move: only this robot's own tracking error matters, so the
    // smaller squeeze clearance is kept from it.
    double wanted = params.path_clearance_m;
    if (other.phase == RobotPhase::parked) {
      wanted = std::min({wanted, params.squeeze_clearance_m, (self.goal - other.state.p).norm()});
    }
    return std::min(wanted, now - 1e-6);
  }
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
    if (leaves_arena(path, params, arena, Arena::kPlanGapM)) return false;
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
                                               params.b_max, plan_length_s(params), params)
                       : make_segment(robot.state, heading, accel, plan_length_s(params), params);
        const double path_accel = half_speed ? 0.0 : accel;
        if (evaluate(path, heading, path_accel, squeeze)) {
          take(path, heading, path_accel);
          best.clear = true;
          return best;
        }
      }
    }
  }
  const Trajectory stop =
      make_stop(robot.state, robot.state.heading, plan_length_s(params), params);
  best.clear = evaluate(stop, robot.state.heading, 0.0, false);
  if (best.clear || best_ratio < 0.0) take(stop, robot.state.heading, 0.0);
  return best;
}

namespace {

// The wall rule of scored coordination's safety test: a sample may not be further out of the
// arena than the path's start.
class WallRule {
 public:
  WallRule(const Vec2& start, const Params& params, const Arena& arena)
      : arena_(arena),
        radius_m_(params.radius_m),
        start_out_m_(arena.outside_m(start, params.radius_m, Arena::kPlanGapM)) {}
  bool breaks(const Vec2& p) const {
    return arena_.outside_m(p, radius_m_, Arena::kPlanGapM) > start_out_m_ + 1e-9;
  }

 private:
  const Arena& arena_;
  double radius_m_, start_out_m_;
};

// Sample positions of `path` at the book's times, and the smallest ratio of distance to required
// clearance over the neighbours (full: the fallback's measure), or only whether it keeps every
// clearance (clear: the safety test, with early exits).
class ClearanceTest {
 public:
  ClearanceTest(const std::vector<RobotView>& robots, int self, std::span<const int> neighbors,
                const PathBook& book, const Params& params, const Arena& arena)
      : neighbors_(neighbors), book_(book), params_(params), arena_(arena) {
    // The required clearances depend on the robots only, not on the candidate: once per call.
    required_.reserve(neighbors.size());
    near2_.reserve(neighbors.size());
    for (int j : neighbors) {
      const double req = required_clearance(robots[self], robots[j], params);
      required_.push_back(req);
      // Below this squared distance a sample may break the clearance; at or above it, it
      // certainly does not (the margin covers the rounding of sqrt(d2) / req).
      near2_.push_back(req > 0.0 ? req * req * (1.0 + 1e-9) : -1.0);
    }
  }

  // Ratio >= 1 keeps every clearance; -1 when the path leaves the arena over the look-ahead.
  double ratio(const Trajectory& path) {
    samples_.resize(book_.count());
    const WallRule wall(path.start().p, params_, arena_);
    for (int k = 0; k < book_.count(); ++k) {
      samples_[k] = path.state_at(k * book_.step()).p;
      if (wall.breaks(samples_[k])) return -1.0;
    }
    double worst = std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < neighbors_.size(); ++n) {
      worst =
          std::min(worst, clearance_ratio(samples_, book_.samples(neighbors_[n]), required_[n]));
    }
    return worst;
  }

  // Exactly ratio(path) >= 1: every sample stays in the arena and, for every neighbour,
  // sqrt(d2) / req >= 1 at every sample (the minimum over samples commutes with the monotone
  // sqrt and division). Returns at the first sample that fails.
  bool clear(const Trajectory& path) const {
    return clear_at(path.start().p, [&](int k) { return path.state_at(k * book_.step()).p; });
  }
  // The same, for a path whose samples at the book's times are given.
  bool clear(std::span<const Vec2> samples, const Vec2& start) const {
    return clear_at(start, [&](int k) { return samples[k]; });
  }

 private:
  template <class SampleAt>
  bool clear_at(const Vec2& start, const SampleAt& sample_at) const {
    const WallRule wall(start, params_, arena_);
    const std::size_t m = neighbors_.size();
    for (int k : book_.coarse_to_fine()) {
      const Vec2 p = sample_at(k);
      if (wall.breaks(p)) return false;
      for (std::size_t n = 0; n < m; ++n) {
        const double d2 = (p - book_.samples(neighbors_[n])[k]).squaredNorm();
        if (d2 < near2_[n] && std::sqrt(d2) / required_[n] < 1.0) return false;
      }
    }
    return true;
  }

  std::span<const int> neighbors_;
  const PathBook& book_;
  const Params& params_;
  const Arena& arena_;
  std::vector<double> required_, near2_;
  std::vector<Vec2> samples_;
};

struct Candidate {
  Trajectory path;
  double heading = 0.0;
  double accel = 0.0;
  double score = 0.0;
  bool approach = false;
};

}  // namespace

double predicted_arrival_s(const Trajectory& path, const RobotView& robot, const Params& params) {
  const double horizon = path.duration();
  const double omega = params.omega_max_rad_s();
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 4; ++k) {
    const double t = horizon * k / 4.0;
    const RobotState s = path.state_at(t);
    const double straight = t + straight_line_time(robot.distance_to_go_m(s.p), s.v, params);
    // The turn only adds (and rounding is monotone): no arctangent for a time that cannot win.
    if (straight >= best) continue;
    const Vec2 to_aim = robot.aim() - s.p;
    const double turn =
        to_aim.norm() > 1e-9 ? std::abs(wrap_angle(heading_of(to_aim) - s.heading)) : 0.0;
    best = std::min(best, straight + turn / omega);
  }
  return best;
}

bool keeps_clear(const std::vector<RobotView>& robots, int self, const Trajectory& path,
                 std::span<const int> neighbors, const PathBook& book, const Params& params,
                 const Arena& arena) {
  return ClearanceTest(robots, self, neighbors, book, params, arena).clear(path);
}

bool stays_inside(std::span<const Vec2> samples, const Vec2& start, const Params& params,
                  const Arena& arena) {
  const WallRule wall(start, params, arena);
  return std::none_of(samples.begin(), samples.end(),
                      [&](const Vec2& p) { return wall.breaks(p); });
}

SampledChoice scored_motion(const std::vector<RobotView>& robots, int self, double accel,
                            const CheckedPath& own, std::span<const int> neighbors,
                            const PathBook& book, const PreviousChoice& previous,
                            const Params& params, const Arena& arena,
                            std::span<const Vec2> own_samples) {
  const RobotView& robot = robots[self];
  const RobotState& s = robot.state;
  const double goal_heading = robot.goal_heading();
  const double step = deg_to_rad(params.sample_step_deg);
  const int steps = static_cast<int>(std::floor(params.theta_max_rad() / step + 1e-9));
  const double max_turn = params.omega_max_rad_s() * params.dt_s;
  const double horizon = plan_length_s(params);
  ClearanceTest test(robots, self, neighbors, book, params, arena);

  SampledChoice out;
  // The planner's command wins whenever it is safe: coordination corrects what is unsafe only.
  if (own_samples.empty() ? test.clear(own.path) : test.clear(own_samples, own.path.start().p)) {
    out.path = own;
    out.clear = true;
    out.own = true;
    return out;
  }

  const double prev_side = previous.coordinated && std::abs(previous.deviation_rad) > 0.5 * step
                               ? (previous.deviation_rad > 0.0 ? 1.0 : -1.0)
                               : 0.0;
  auto penalty = [&](double heading) {
    const double dev = wrap_angle(heading - goal_heading);
    const double side = std::abs(dev) > 0.5 * step ? (dev > 0.0 ? 1.0 : -1.0) : 0.0;
    double extra = side > 0.0 ? params.keep_right_s : 0.0;
    if (prev_side != 0.0 && side == -prev_side) extra += params.hysteresis_s;
    return extra;
  };

  std::vector<Candidate> candidates;
  candidates.reserve(4 * (2 * steps + 2) + 2);
  // Untested candidates, best score first; ties go to the one made first (clockwise headings
  // first), deterministically.
  auto worse = [&](int a, int b) {
    const double sa = candidates[a].score, sb = candidates[b].score;
    return sa != sb ? sa > sb : a > b;
  };
  std::priority_queue<int, std::vector<int>, decltype(worse)> queue(worse);
  auto add = [&](Trajectory path, double heading, double path_accel, bool approach = false) {
    const double score = predicted_arrival_s(path, robot, params) + penalty(heading);
    candidates.push_back({std::move(path), wrap_angle(heading), path_accel, score, approach});
    queue.push(static_cast<int>(candidates.size()) - 1);
  };
  std::vector<double> headings;
  headings.reserve(2 * steps + 2);
  for (int k = -steps; k <= steps; ++k) {
    const double heading = goal_heading + k * step;
    if (std::abs(wrap_angle(heading - s.heading)) <= max_turn + 1e-9) headings.push_back(heading);
  }
  // The previous heading, when this interval's turn reaches it. Beyond theta_max of this
  // interval's goal line it is an escape heading: with escapes_compete it waits for the escapes
  // below, and competes with them [ours].
  const bool previous_reachable =
      previous.coordinated && std::abs(wrap_angle(previous.heading - s.heading)) <= max_turn;
  const bool previous_escape =
      previous_reachable && params.escapes_compete &&
      std::abs(wrap_angle(previous.heading - goal_heading)) > params.theta_max_rad() + 1e-9;
  if (previous_reachable && !previous_escape) headings.push_back(previous.heading);
  if (headings.empty()) {
    // Nothing on the grid is reachable this interval: turn as far as allowed towards the goal.
    const double turn = wrap_angle(goal_heading - s.heading);
    headings.push_back(s.heading + std::clamp(turn, -max_turn, max_turn));
  }
  // Slower motions along a heading arrive no earlier than the planner's acceleration along it, so
  // they are made only once that one has proved unsafe.
  const int fast_count = static_cast<int>(headings.size());
  const bool moving = s.v > 1e-3;
  // At rest, the arc of rest_turn `arc` sets off along the current heading, which can be the one
  // way the robot must not go (towards a neighbour it stands next to); its second try at a
  // heading turns in place all the way first, as rest_turn `in_place` does [ours].
  std::optional<Params> turn_in_place;
  if (!moving && params.rest_turn == RestTurn::arc) {
    turn_in_place = params;
    turn_in_place->rest_turn = RestTurn::in_place;
  }
  auto add_slower = [&](int k) {
    const double heading = headings[k];
    if (!moving) {
      if (turn_in_place)
        add(make_segment(s, heading, accel, horizon, *turn_in_place), heading, accel);
      return;
    }
    add(make_segment(s, heading, 0.0, horizon, params), heading, 0.0);
    add(make_segment_to_speed(s, heading, 0.5 * s.v, params.b_max, horizon, params), heading, 0.0);
  };
  for (double heading : headings)
    add(make_segment(s, heading, accel, horizon, params), heading, accel);
  add(make_stop(s, goal_heading, horizon, params), goal_heading, 0.0);
  if (in_approach_range(robot.goal_distance(), s.v, params)) {
    // The approach drives to the goal itself, which is not on the aim's line when routed.
    const Vec2 to_goal = robot.goal - s.p;
    add(make_approach(s, robot.goal, params),
        to_goal.squaredNorm() > 1e-18 ? heading_of(to_goal) : s.heading, 0.0, true);
  }
  std::vector<char> slower_made(fast_count, moving || turn_in_place ? 0 : 1);
  auto take_first_safe = [&] {
    while (!queue.empty()) {
      const int k = queue.top();
      queue.pop();
      if (test.clear(candidates[k].path)) {
        const Candidate& c = candidates[k];
        out.path = {c.path, c.heading, c.accel, 0};
        out.clear = true;
        out.approach = c.approach;
        return true;
      }
      if (k < fast_count && !slower_made[k]) {
        slower_made[k] = 1;
        add_slower(k);
      }
    }
    return false;
  };
  if (take_first_safe()) return out;
  // Boxed in within theta_max of the goal line (a jam in a crowd): back out, on headings beyond
  // theta_max as far as the interval's turn allows, before giving up [ours].
  const int escape_steps = static_cast<int>(std::floor(kPi / step + 1e-9));
  // Held first, an escape heading stays safe for as long as the robot runs ahead of one it
  // yields to, which then sweeps it along, away from its goal, interval after interval; among
  // the other escapes, one that steps aside and lets that robot pass can win.
  if (previous_escape) {
    add(make_segment(s, previous.heading, accel, horizon, params), previous.heading, accel);
    if (moving) {
      add(make_segment_to_speed(s, previous.heading, 0.5 * s.v, params.b_max, horizon, params),
          previous.heading, 0.0);
    }
  }
  for (int k = steps + 1; k <= escape_steps; ++k) {
    for (double sign : {-1.0, 1.0}) {
      double heading = goal_heading + sign * k * step;
      const double turn = wrap_angle(heading - s.heading);
      if (std::abs(turn) > max_turn + 1e-9)
        heading = s.heading + (turn > 0.0 ? max_turn : -max_turn);
      add(make_segment(s, heading, accel, horizon, params), heading, accel);
      if (moving) {
        add(make_segment_to_speed(s, heading, 0.5 * s.v, params.b_max, horizon, params), heading,
            0.0);
      }
    }
  }
  if (take_first_safe()) return out;
  // Nothing keeps every clearance: the largest clearance inside the arena, else stop.
  double best_ratio = -std::numeric_limits<double>::infinity();
  int best = -1;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const double ratio = test.ratio(candidates[k].path);
    if (ratio > best_ratio) {
      best_ratio = ratio;
      best = static_cast<int>(k);
    }
  }
  if (best < 0 || best_ratio < 0.0) {
    const Trajectory stop = make_stop(s, s.heading, horizon, params);
    out.path = {stop, wrap_angle(s.heading), 0.0, 0};
  } else {
    const Candidate& c = candidates[best];
    out.path = {c.path, c.heading, c.accel, 0};
    out.approach = c.approach;
  }
  out.clear = false;
  return out;
}

}  // namespace multinav
