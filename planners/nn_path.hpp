// Cheap positions along a Trajectory, for the oracle and the training penalties, which sample
// thousands of candidate paths per decision. Trajectory::state_at re-integrates every earlier piece
// and wraps headings (std::remainder) on each call; FastPath caches each piece's start state and
// the cosine and sine of its start heading, so a sample on a straight piece needs no
// trigonometry. It evaluates the same closed form in the same order: position(t) equals
// Trajectory::state_at(t).p exactly.
#pragma once

#include <array>

#include "engine/trajectory.hpp"

namespace multinav {

class FastPath {
 public:
  explicit FastPath(const Trajectory& path);
  Vec2 position(double t) const;
  /// An upper bound of the speed along the whole path [m/s].
  double max_speed() const { return max_speed_; }

 private:
  struct Piece {
    double duration, omega, accel;
    Vec2 p0;
    double v0, heading0, c0, s0;
  };
  std::array<Piece, Trajectory::kMaxPieces> pieces_{};
  int count_ = 0;
  RobotState end_;
  double max_speed_ = 0.0;
};

}  // namespace multinav
