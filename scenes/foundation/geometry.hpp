// Small geometry vocabulary shared by every module. Angles are radians in code.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace multinav {

using Vec2 = Eigen::Vector2d;

inline constexpr double kPi = std::numbers::pi;

inline constexpr double deg_to_rad(double deg) {
  return deg * (kPi / 180.0);
}
inline constexpr double rad_to_deg(double rad) {
  return rad * (180.0 / kPi);
}

/// Wraps an angle into (-pi, pi].
inline double wrap_angle(double a) {
  // remainder() is costly and most angles are in range already, where it returns them as they
  // are (the quotient rounds to 0; at exactly +-pi to even, 0, too).
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

inline Vec2 unit_vector(double heading_rad) {
  return Vec2(std::cos(heading_rad), std::sin(heading_rad));
}

/// 2-D cross product (z component).
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Heading of a vector; 0 for the zero vector.
inline double heading_of(const Vec2& v) {
  return std::atan2(v.y(), v.x());
}

}  // namespace multinav
