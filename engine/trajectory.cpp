#include "engine/trajectory.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

namespace multinav {

namespace {

// advance() with the cosine and sine of s.heading given (Trajectory's knots carry them).
RobotState advance_from(const RobotState& s, double c0, double s0, const MotionPiece& piece,
                        double t) {
  const double a = piece.accel;
  const double w = piece.omega_rad_s;
  const double v1 = std::max(0.0, s.v + a * t);
  RobotState out;
  out.v = v1;
  out.heading = s.heading + w * t;
  if (w == 0.0) {
    const double dist = s.v * t + 0.5 * a * t * t;
    out.p = s.p + std::max(0.0, dist) * Vec2(c0, s0);
  } else {
    // x(t) = [(v0 + a t) sin(psi)/w + a cos(psi)/w^2], y(t) = [-(v0 + a t) cos(psi)/w +
    // a sin(psi)/w^2], both evaluated between psi0 and psi0 + w t (integration by parts).
    const double c1 = std::cos(out.heading), s1 = std::sin(out.heading);
    const double vt = s.v + a * t;
    const double inv_w = 1.0 / w, inv_w2 = inv_w * inv_w;
    const double dx = (vt * s1 - s.v * s0) * inv_w + a * (c1 - c0) * inv_w2;
    const double dy = (-vt * c1 + s.v * c0) * inv_w + a * (s1 - s0) * inv_w2;
    out.p = s.p + Vec2(dx, dy);
  }
  out.heading = wrap_angle(out.heading);
  return out;
}

}  // namespace

RobotState advance(const RobotState& s, const MotionPiece& piece, double t) {
  return advance_from(s, std::cos(s.heading), std::sin(s.heading), piece, t);
}

void Trajectory::append(const MotionPiece& piece) {
  if (!(piece.duration_s > 0.0)) return;
  assert(count_ < kMaxPieces);
  if (count_ >= kMaxPieces) return;
  const Knot& k = knots_[count_];
  const RobotState end = advance_from(k.s, k.cos_h, k.sin_h, piece, piece.duration_s);
  // A piece that does not turn usually ends on the heading it began with, bit for bit: its
  // cosine and sine are the knot's (the same function of the same bits), with no new sincos.
  knots_[count_ + 1] =
      std::bit_cast<std::uint64_t>(end.heading) == std::bit_cast<std::uint64_t>(k.s.heading)
          ? Knot{end, k.cos_h, k.sin_h}
          : Knot::at(end);
  pieces_[count_++] = piece;
  duration_ += piece.duration_s;
}

void Trajectory::append_capped(double duration_s, double omega_rad_s, double accel, double v_cap) {
  if (!(duration_s > 0.0)) return;
  const double v0 = end().v;
  double t_switch = duration_s;
  double hold_speed_accel = 0.0;
  if (accel > 0.0 && v0 < v_cap) {
    t_switch = std::min(duration_s, (v_cap - v0) / accel);
  } else if (accel > 0.0) {
    t_switch = 0.0;  // already at the cap: cruise
  } else if (accel < 0.0) {
    t_switch = std::min(duration_s, v0 / -accel);
  }
  append({t_switch, omega_rad_s, accel});
  append({duration_s - t_switch, omega_rad_s, hold_speed_accel});
}

RobotState Trajectory::state_at(double t) const {
  double remaining = std::max(0.0, t);
  for (int k = 0; k < count_; ++k) {
    const MotionPiece& piece = pieces_[k];
    if (remaining <= piece.duration_s) {
      const Knot& knot = knots_[k];
      return advance_from(knot.s, knot.cos_h, knot.sin_h, piece, remaining);
    }
    remaining -= piece.duration_s;
  }
  return knots_[count_].s;
}

Trajectory Trajectory::suffix(double t0) const {
  Trajectory out(state_at(t0));
  double elapsed = 0.0;
  for (int k = 0; k < count_; ++k) {
    const MotionPiece& piece = pieces_[k];
    const double begin = elapsed, end = elapsed + piece.duration_s;
    elapsed = end;
    if (end <= t0) continue;
    MotionPiece rest = piece;
    rest.duration_s = end - std::max(begin, t0);
    out.append(rest);
  }
  return out;
}

Trajectory Trajectory::truncated(double t1) const {
  Trajectory out(start());
  double elapsed = 0.0;
  for (int k = 0; k < count_ && elapsed < t1; ++k) {
    MotionPiece piece = pieces_[k];
    piece.duration_s = std::min(piece.duration_s, t1 - elapsed);
    elapsed += pieces_[k].duration_s;
    out.append(piece);
  }
  return out;
}

void Trajectory::append_all(const Trajectory& next) {
  for (int k = 0; k < next.count_; ++k) append(next.pieces_[k]);
}

Trajectory make_segment(const RobotState& s, double target_heading, double accel, double duration_s,
                        const RobotModel& model, const Params& params) {
  const double omega = params.omega_max_rad_s();
  const double turn = wrap_angle(target_heading - s.heading);
  const double t_arc = std::min(duration_s, std::abs(turn) / omega);
  Trajectory traj(s);
  const double signed_omega = turn >= 0.0 ? omega : -omega;
  // A robot at rest turns in place first: an arc from standstill creeps along the old heading,
  // e.g. into the wall it stopped at [ours]. `in_place` turns the whole way before driving off;
  // `arc` only until the target is 90 deg ahead, then accelerates through the rest of the turn as
  // a moving robot does (the spiral is centimetres wide), so a start facing away from the goal
  // does not cost the whole turn.
  double t_still = 0.0;
  if (s.v <= 0.0) {
    const double beyond_quarter = std::max(0.0, std::abs(turn) - 0.5 * kPi);
    t_still =
        params.rest_turn == RestTurn::in_place ? t_arc : std::min(t_arc, beyond_quarter / omega);
  }
  traj.append_capped(t_still, signed_omega, 0.0, model.v_max);
  traj.append_capped(t_arc - t_still, signed_omega, accel, model.v_max);
  // Then straight on the heading the arc ended on (the target, unless the interval ran out).
  traj.append_capped(duration_s - t_arc, 0.0, accel, model.v_max);
  return traj;
}

Trajectory make_segment_to_speed(const RobotState& s, double target_heading, double target_speed,
                                 double speed_rate, double duration_s, const Params& params) {
  const double omega = params.omega_max_rad_s();
  const double turn = wrap_angle(target_heading - s.heading);
  const double t_arc = std::min(duration_s, std::abs(turn) / omega);
  const double signed_omega = turn >= 0.0 ? omega : -omega;
  const double dv = target_speed - s.v;
  const double accel = dv >= 0.0 ? speed_rate : -speed_rate;
  const double t_speed = std::min(duration_s, std::abs(dv) / speed_rate);
  // Up to four pieces: split the arc/straight boundary and the speed-change boundary.
  Trajectory traj(s);
  const double cuts[] = {std::min(t_arc, t_speed), std::max(t_arc, t_speed)};
  double t = 0.0;
  for (double cut : {cuts[0], cuts[1], duration_s}) {
    if (cut <= t) continue;
    const double mid = 0.5 * (t + cut);
    traj.append({cut - t, mid < t_arc ? signed_omega : 0.0, mid < t_speed ? accel : 0.0});
    t = cut;
  }
  return traj;
}

Trajectory make_stop(const RobotState& s, double target_heading, double duration_s,
                     const RobotModel& model, const Params& params) {
  Trajectory traj(s);
  const double t_brake = std::min(duration_s, s.v / model.b_max);
  traj.append({t_brake, 0.0, -model.b_max});
  const double omega = params.omega_max_rad_s();
  const double turn = wrap_angle(target_heading - traj.end().heading);
  const double t_turn = std::min(duration_s - t_brake, std::abs(turn) / omega);
  traj.append({t_turn, turn >= 0.0 ? omega : -omega, 0.0});
  traj.append({duration_s - t_brake - t_turn, 0.0, 0.0});
  return traj;
}

namespace {

// Pieces of the time-optimal straight stop from speed v0 over `distance`: accelerate at a_max up to
// v_max, cruise, brake at b_max. Returns {t_accel, t_cruise, t_brake, v_peak}.
struct StraightProfile {
  double t_accel, t_cruise, t_brake, v_peak;
};

StraightProfile fastest_profile(double distance, double v0, const RobotModel& m) {
  const double a = m.a_max, b = m.b_max;
  v0 = std::min(v0, m.v_max);
  // Braking at b_max from v0 would overshoot: brake harder, at v0^2 / (2 d), to stop on the goal
  // (only reachable with odd parameters).
  if (v0 * v0 / (2.0 * b) >= distance) {
    const double t = distance > 0.0 && v0 > 0.0 ? 2.0 * distance / v0 : 0.0;
    return {0.0, 0.0, t, v0};
  }
  // Peak speed of the accelerate-then-brake triangle: (vp^2 - v0^2)/(2a) + vp^2/(2b) = d.
  double vp = std::sqrt((2.0 * distance + v0 * v0 / a) / (1.0 / a + 1.0 / b));
  double t_cruise = 0.0;
  if (vp > m.v_max) {
    vp = m.v_max;
    const double d_acc = (vp * vp - v0 * v0) / (2.0 * a);
    const double d_brk = vp * vp / (2.0 * b);
    t_cruise = (distance - d_acc - d_brk) / vp;
  }
  return {(vp - v0) / a, t_cruise, vp / b, vp};
}

}  // namespace

double straight_line_time(double distance, double v0, const RobotModel& model) {
  if (distance <= 0.0) return 0.0;
  const StraightProfile prof = fastest_profile(distance, v0, model);
  return prof.t_accel + prof.t_cruise + prof.t_brake;
}

Trajectory make_approach(const RobotState& s, const Vec2& goal, const RobotModel& model,
                         const Params& params) {
  const Vec2 to_goal = goal - s.p;
  const double d = to_goal.norm();
  RobotState start = s;
  if (d > 1e-12) start.heading = heading_of(to_goal);
  Trajectory traj(start);
  if (d <= 1e-12) return traj;
  const bool uniform = params.approach_profile == ApproachProfile::uniform;
  if (uniform && s.v >= params.approach_min_speed && s.v > 0.0) {
    // Uniform braking: the paper's "starts decelerating and stops at the goal".
    const double t = 2.0 * d / s.v;
    traj.append({t, 0.0, -s.v / t});
  } else {
    const StraightProfile prof = fastest_profile(d, s.v, model);
    traj.append({prof.t_accel, 0.0, model.a_max});
    traj.append({prof.t_cruise, 0.0, 0.0});
    traj.append({prof.t_brake, 0.0, -prof.v_peak / std::max(prof.t_brake, 1e-300)});
  }
  return traj;
}

bool in_approach_range(double goal_distance, double speed, const RobotModel& model,
                       const Params& params) {
  const double braking = speed * speed / (2.0 * model.b_max);
  if (params.approach_profile == ApproachProfile::fastest) {
    // The braking distance, plus what one check step covers, so that a free robot sampled every
    // check_step_s never passes the point where it must brake; and a slow robot within a robot's
    // diameter of its goal commits to it rather than being held off it by a neighbour.
    const double range = std::max(braking + speed * params.check_step_s, 2.0 * model.radius_m);
    return goal_distance <= range + 1e-9;
  }
  return goal_distance <= std::max(params.d_min_m, braking);
}

bool leaves_arena(const Trajectory& path, const RobotModel& model, const Params& params,
                  const Arena& arena, double gap_m) {
  const double r = model.radius_m;
  const double start_out = arena.outside_m(path.start().p, r, gap_m);
  const int steps = params.check_steps(params.dt_s);
  for (int k = 1; k <= steps; ++k) {
    const double t = params.dt_s * k / steps;
    if (arena.outside_m(path.state_at(t).p, r, gap_m) > start_out + 1e-9) return true;
  }
  return false;
}

}  // namespace multinav
