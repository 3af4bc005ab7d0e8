#include "planners/nn_path.hpp"

#include <algorithm>
#include <cmath>

namespace multinav {

FastPath::FastPath(const Trajectory& path) {
  RobotState s = path.start();
  max_speed_ = s.v;
  count_ = path.piece_count();
  for (int k = 0; k < count_; ++k) {
    const MotionPiece& m = path.piece(k);
    pieces_[k] = {m.duration_s,        m.omega_rad_s,      m.accel, s.p, s.v, s.heading,
                  std::cos(s.heading), std::sin(s.heading)};
    s = advance(s, m, m.duration_s);
    max_speed_ = std::max(max_speed_, s.v);
  }
  end_ = s;
}

Vec2 FastPath::position(double t) const {
  // The same piece selection and closed form as Trajectory::state_at and advance().
  double remaining = std::max(0.0, t);
  for (int k = 0; k < count_; ++k) {
    const Piece& q = pieces_[k];
    if (remaining <= q.duration) {
      const double a = q.accel, w = q.omega;
      if (w == 0.0) {
        const double dist = std::max(0.0, q.v0 * remaining + 0.5 * a * remaining * remaining);
        return Vec2(q.p0.x() + dist * q.c0, q.p0.y() + dist * q.s0);
      }
      const double h1 = q.heading0 + w * remaining;
      const double c1 = std::cos(h1), s1 = std::sin(h1);
      const double vt = q.v0 + a * remaining;
      const double inv_w = 1.0 / w, inv_w2 = inv_w * inv_w;
      const double dx = (vt * s1 - q.v0 * q.s0) * inv_w + a * (c1 - q.c0) * inv_w2;
      const double dy = (-vt * c1 + q.v0 * q.c0) * inv_w + a * (s1 - q.s0) * inv_w2;
      return q.p0 + Vec2(dx, dy);
    }
    remaining -= q.duration;
  }
  return end_.p;
}

}  // namespace multinav
