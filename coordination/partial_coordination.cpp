#include "coordination/partial_coordination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>

#include "engine/critical.hpp"

namespace multinav {
namespace {

// Whether turning from `from` to `to` takes more than the interval's turn `max_turn` (beyond a
// rounding slack).
bool turn_exceeds(double from, double to, double max_turn) {
  return std::abs(wrap_angle(to - from)) > max_turn + 1e-9;
}

// `to` when the interval's turn reaches it from `from`, else as far towards it as the turn allows.
double turn_limited(double from, double to, double max_turn) {
  if (!turn_exceeds(from, to, max_turn)) return to;
  return from + (wrap_angle(to - from) > 0.0 ? max_turn : -max_turn);
}

}  // namespace

double plan_length_s(const Params& params) {
  return std::max(params.horizon_s, params.dt_s);
}

CheckedPath checked_segment(const RobotView& robot, double heading, double accel,
                            const Params& params, const Arena& arena) {
  const RobotState& s = robot.state;
  const double max_turn = params.omega_max_rad_s() * params.dt_s;
  CheckedPath out;
  out.accel = accel;
  const bool stop_mode = params.on_violation == OnViolation::stop;
  auto stopped = [&](double turn_to) {
    out.path = make_stop(s, turn_to, plan_length_s(params), robot.model, params);
    out.heading = out.path.end().heading;
    out.violations = 1;
    return out;
  };
  double target = heading;
  if (turn_exceeds(s.heading, heading, max_turn)) {
    if (stop_mode) return stopped(s.heading);
    target = turn_limited(s.heading, heading, max_turn);
    out.violations = 1;
  }
  Trajectory path = make_segment(s, target, accel, plan_length_s(params), robot.model, params);
  if (!leaves_arena(path, robot.model, params, arena, Arena::kPlanGapM)) {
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
      if (turn_exceeds(s.heading, candidate, max_turn)) continue;
      Trajectory p = make_segment(s, candidate, accel, plan_length_s(params), robot.model, params);
      if (!leaves_arena(p, robot.model, params, arena, Arena::kPlanGapM)) {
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
  // Every clearance is the pair's: a margin over the two radii (scenes/robot_model.hpp) [ours].
  const ClearanceMargins margins = clearance_margins(params);
  const double r_self = self.model.radius_m, r_other = other.model.radius_m;
  if (params.partial_coordination == PartialCoordination::scored) {
    // A parked robot does not move: only this robot's own tracking error matters, so the
    // smaller squeeze clearance is kept from it.
    double wanted = margins.path(r_self, r_other);
    if (other.phase == RobotPhase::parked) {
      // Never more than it is from this robot's goal (goals may be r_i + r_j apart), unless
      // either goal is only a point its robot steps aside to (coordination/step_aside.hpp): a
      // robot parked there steps further aside instead [ours].
      const double squeeze = margins.squeeze(r_self, r_other);
      wanted = std::min(wanted, self.stepping_aside || other.stepping_aside
                                    ? squeeze
                                    : std::min(squeeze, (self.goal - other.state.p).norm()));
    }
    return std::min(wanted, now - 1e-6);
  }
  if (in_end_game(self, params) || in_end_game(other, params)) {
    // Near goals robots may have to pass closer than the parked clearance (a goal can lie next to
    // another robot's start); they may close in down to the squeeze clearance, no further [ours].
    const double wanted = margins.parked(r_self, r_other);
    return now >= wanted ? wanted : std::min(now - 1e-6, margins.squeeze(r_self, r_other));
  }
  return std::min(margins.path(r_self, r_other), now - 1e-6);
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
  const double speed = std::min(self.state.v + accel * params.dt_s, self.model.v_max);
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
  const ClearanceMargins squeeze_margins = clearance_margins(params);
  auto evaluate = [&](const Trajectory& path, double heading, double path_accel, bool squeeze) {
    if (leaves_arena(path, robot.model, params, arena, Arena::kPlanGapM)) return false;
    for (int k = 0; k < book.count(); ++k) samples[k] = path.state_at(k * book.step()).p;
    double ratio = std::numeric_limits<double>::infinity();
    for (int j : neighbors) {
      double req = required_clearance(robot, robots[j], params);
      if (squeeze && robots[j].phase == RobotPhase::parked) {
        req =
            std::min(req, squeeze_margins.squeeze(robot.model.radius_m, robots[j].model.radius_m));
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
        if (turn_exceeds(robot.state.heading, heading, max_turn)) {
          // Escapes turn as far as the interval allows (a robot at rest turns in place).
          if (!escape) continue;
          heading = turn_limited(robot.state.heading, heading, max_turn);
        }
        const Trajectory path =
            half_speed ? make_segment_to_speed(robot.state, heading, 0.5 * robot.state.v,
                                               robot.model.b_max, plan_length_s(params), params)
                       : make_segment(robot.state, heading, accel, plan_length_s(params),
                                      robot.model, params);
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
      make_stop(robot.state, robot.state.heading, plan_length_s(params), robot.model, params);
  best.clear = evaluate(stop, robot.state.heading, 0.0, false);
  if (best.clear || best_ratio < 0.0) take(stop, robot.state.heading, 0.0);
  return best;
}

namespace {

// The wall rule of scored coordination's safety test: a sample may not be further out of the
// arena than the path's start.
class WallRule {
 public:
  WallRule(const Vec2& start, const RobotModel& model, const Arena& arena)
      : arena_(arena),
        radius_m_(model.radius_m),
        start_out_m_(arena.outside_m(start, model.radius_m, Arena::kPlanGapM)) {}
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
      : neighbors_(neighbors),
        book_(book),
        params_(params),
        arena_(arena),
        model_(robots[self].model) {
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
    const WallRule wall(path.start().p, model_, arena_);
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
    const WallRule wall(start, model_, arena_);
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
  /// The deciding robot's model (its disk for the wall rule).
  RobotModel model_;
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

// Which side of the goal line a deviation lies on: +1 left, -1 right, 0 within half a grid step.
double side_of(double deviation_rad, double step_rad) {
  return std::abs(deviation_rad) > 0.5 * step_rad ? (deviation_rad > 0.0 ? 1.0 : -1.0) : 0.0;
}

// Scored coordination's candidate motions for one robot, made family by family, and the one
// scoring loop that tests them for safety best score first [ours]. Ties of score go to the
// candidate made first (clockwise headings first), so the order in which the families are made
// is part of the result.
class ScoredCandidates {
 public:
  ScoredCandidates(const RobotView& robot, double accel, const PreviousChoice& previous,
                   const Params& params, ClearanceTest& test)
      : robot_(robot),
        s_(robot.state),
        accel_(accel),
        previous_(previous),
        params_(params),
        test_(test),
        goal_heading_(robot.goal_heading()),
        step_(deg_to_rad(params.sample_step_deg)),
        steps_(static_cast<int>(std::floor(params.theta_max_rad() / step_ + 1e-9))),
        max_turn_(params.omega_max_rad_s() * params.dt_s),
        horizon_(plan_length_s(params)),
        moving_(s_.v > 1e-3),
        previous_side_(previous.coordinated ? side_of(previous.deviation_rad, step_) : 0.0),
        queue_(Worse{&candidates_}) {
    // The previous heading, when this interval's turn reaches it. Beyond theta_max of this
    // interval's goal line it is an escape heading: with escapes_compete it waits for the escapes
    // and competes with them [ours].
    const bool previous_reachable =
        previous.coordinated && std::abs(wrap_angle(previous.heading - s_.heading)) <= max_turn_;
    previous_escape_ =
        previous_reachable && params.escapes_compete &&
        std::abs(wrap_angle(previous.heading - goal_heading_)) > params.theta_max_rad() + 1e-9;
    previous_first_ = previous_reachable && !previous_escape_;
    // At rest, the arc of rest_turn `arc` sets off along the current heading, which can be the one
    // way the robot must not go (towards a neighbour it stands next to); its second try at a
    // heading turns in place all the way first, as rest_turn `in_place` does [ours].
    if (!moving_ && params.rest_turn == RestTurn::arc) {
      turn_in_place_ = params;
      turn_in_place_->rest_turn = RestTurn::in_place;
    }
    candidates_.reserve(4 * (2 * steps_ + 2) + 2);
    headings_.reserve(2 * steps_ + 2);
  }
  ScoredCandidates(const ScoredCandidates&) = delete;
  ScoredCandidates& operator=(const ScoredCandidates&) = delete;

  // The first candidates: the planner's acceleration along every heading on the grid within
  // theta_max of the goal line that the interval's turn allows, and along the previous heading
  // (unless it is an escape); stopping; and the final approach when in range.
  void add_first() {
    for (int k = -steps_; k <= steps_; ++k) {
      const double heading = goal_heading_ + k * step_;
      if (!turn_exceeds(s_.heading, heading, max_turn_)) headings_.push_back(heading);
    }
    if (previous_first_) headings_.push_back(previous_.heading);
    // Nothing on the grid is reachable this interval: turn as far as allowed towards the goal.
    if (headings_.empty()) headings_.push_back(turn_limited(s_.heading, goal_heading_, max_turn_));
    for (double heading : headings_) add_at_accel(heading, params_);
    add(make_stop(s_, goal_heading_, horizon_, robot_.model, params_), goal_heading_, 0.0);
    if (in_approach_range(robot_.goal_distance(), s_.v, robot_.model, params_)) {
      // The approach drives to the goal itself, which is not on the aim's line when routed.
      const Vec2 to_goal = robot_.goal - s_.p;
      add(make_approach(s_, robot_.goal, robot_.model, params_),
          to_goal.squaredNorm() > 1e-18 ? heading_of(to_goal) : s_.heading, 0.0, true);
    }
  }

  // Boxed in within theta_max of the goal line (a jam in a crowd): back out, on headings beyond
  // theta_max as far as the interval's turn allows [ours]. Held first, an escape heading stays
  // safe for as long as the robot runs ahead of one it yields to, which then sweeps it along, away
  // from its goal, interval after interval; among the other escapes, one that steps aside and lets
  // that robot pass can win.
  void add_escapes() {
    if (previous_escape_) add_escape(previous_.heading);
    const int escape_steps = static_cast<int>(std::floor(kPi / step_ + 1e-9));
    for (int k = steps_ + 1; k <= escape_steps; ++k) {
      for (double sign : {-1.0, 1.0}) {
        add_escape(turn_limited(s_.heading, goal_heading_ + sign * k * step_, max_turn_));
      }
    }
  }

  // The scoring loop: the untested candidates, best score first, until one is safe. A heading of
  // the first candidates that proved unsafe at the planner's acceleration gets its slower motions.
  std::optional<SampledChoice> first_safe() {
    while (!queue_.empty()) {
      const int k = queue_.top();
      queue_.pop();
      if (test_.clear(candidates_[k].path)) return chosen(candidates_[k], true);
      if (k < static_cast<int>(headings_.size())) add_slower(headings_[k]);
    }
    return std::nullopt;
  }

  // Nothing keeps every clearance: the candidate with the largest clearance inside the arena
  // (the first on ties), else stopping.
  SampledChoice largest_clearance() {
    double best_ratio = -std::numeric_limits<double>::infinity();
    int best = -1;
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      const double ratio = test_.ratio(candidates_[k].path);
      if (ratio > best_ratio) {
        best_ratio = ratio;
        best = static_cast<int>(k);
      }
    }
    if (best >= 0 && best_ratio >= 0.0) return chosen(candidates_[best], false);
    SampledChoice out;
    out.path = {make_stop(s_, s_.heading, horizon_, robot_.model, params_), wrap_angle(s_.heading),
                0.0, 0};
    return out;
  }

 private:
  // Lower is better: predicted arrival plus the costs of passing on the left and of changing
  // sides from the previous corrected choice.
  double score(const Trajectory& path, double heading) const {
    const double side = side_of(wrap_angle(heading - goal_heading_), step_);
    double extra = side > 0.0 ? params_.keep_right_s : 0.0;
    if (previous_side_ != 0.0 && side == -previous_side_) extra += params_.hysteresis_s;
    return predicted_arrival_s(path, robot_, params_) + extra;
  }

  void add(Trajectory path, double heading, double accel, bool approach = false) {
    const double path_score = score(path, heading);
    candidates_.push_back({std::move(path), wrap_angle(heading), accel, path_score, approach});
    queue_.push(static_cast<int>(candidates_.size()) - 1);
  }

  // The planner's acceleration along `heading` (with `params`: the robot's, or turning in place).
  void add_at_accel(double heading, const Params& params) {
    add(make_segment(s_, heading, accel_, horizon_, robot_.model, params), heading, accel_);
  }
  void add_holding_speed(double heading) {
    add(make_segment(s_, heading, 0.0, horizon_, robot_.model, params_), heading, 0.0);
  }
  // Slowing to half speed at b_max; half of a standstill is stopping, which is a candidate of its
  // own.
  void add_half_speed(double heading) {
    if (moving_) {
      add(make_segment_to_speed(s_, heading, 0.5 * s_.v, robot_.model.b_max, horizon_, params_),
          heading, 0.0);
    }
  }
  // Slower motions along a heading arrive no earlier than the planner's acceleration along it, so
  // they are made only once that one has proved unsafe. At rest: turning in place first.
  void add_slower(double heading) {
    if (moving_) {
      add_holding_speed(heading);
      add_half_speed(heading);
    } else if (turn_in_place_) {
      add_at_accel(heading, *turn_in_place_);
    }
  }
  void add_escape(double heading) {
    add_at_accel(heading, params_);
    add_half_speed(heading);
  }

  static SampledChoice chosen(const Candidate& c, bool clear) {
    SampledChoice out;
    out.path = {c.path, c.heading, c.accel, 0};
    out.clear = clear;
    out.approach = c.approach;
    return out;
  }

  // Orders the queue: a is worse than b when it scores more, or scores the same and was made
  // later.
  struct Worse {
    const std::vector<Candidate>* candidates;
    bool operator()(int a, int b) const {
      const double sa = (*candidates)[a].score, sb = (*candidates)[b].score;
      return sa != sb ? sa > sb : a > b;
    }
  };

  const RobotView& robot_;
  const RobotState& s_;
  const double accel_;
  const PreviousChoice& previous_;
  const Params& params_;
  ClearanceTest& test_;
  const double goal_heading_, step_;
  const int steps_;
  const double max_turn_, horizon_;
  const bool moving_;
  const double previous_side_;
  bool previous_escape_ = false, previous_first_ = false;
  std::optional<Params> turn_in_place_;
  // The first candidates' headings; candidate k < headings_.size() is the planner's
  // acceleration along headings_[k].
  std::vector<double> headings_;
  std::vector<Candidate> candidates_;
  std::priority_queue<int, std::vector<int>, Worse> queue_;
};

}  // namespace

double predicted_arrival_s(const Trajectory& path, const RobotView& robot, const Params& params) {
  const double horizon = path.duration();
  const double omega = params.omega_max_rad_s();
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 4; ++k) {
    const double t = horizon * k / 4.0;
    const RobotState s = path.state_at(t);
    const double straight = t + straight_line_time(robot.distance_to_go_m(s.p), s.v, robot.model);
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

bool stays_inside(std::span<const Vec2> samples, const Vec2& start, const RobotModel& model,
                  const Arena& arena) {
  const WallRule wall(start, model, arena);
  return std::none_of(samples.begin(), samples.end(),
                      [&](const Vec2& p) { return wall.breaks(p); });
}

SampledChoice scored_motion(const std::vector<RobotView>& robots, int self, double accel,
                            const CheckedPath& own, std::span<const int> neighbors,
                            const PathBook& book, const PreviousChoice& previous,
                            const Params& params, const Arena& arena,
                            std::span<const Vec2> own_samples) {
  ClearanceTest test(robots, self, neighbors, book, params, arena);
  // The planner's command wins whenever it is safe: coordination corrects what is unsafe only.
  if (own_samples.empty() ? test.clear(own.path) : test.clear(own_samples, own.path.start().p)) {
    SampledChoice out;
    out.path = own;
    out.clear = true;
    out.own = true;
    return out;
  }
  ScoredCandidates candidates(robots[self], accel, previous, params, test);
  candidates.add_first();
  if (std::optional<SampledChoice> safe = candidates.first_safe()) return std::move(*safe);
  candidates.add_escapes();
  if (std::optional<SampledChoice> safe = candidates.first_safe()) return std::move(*safe);
  return candidates.largest_clearance();
}

}  // namespace multinav
