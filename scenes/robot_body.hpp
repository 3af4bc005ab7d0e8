// A robot's body and limits: the definition struct every robot carries (issue 23), like Box2D's
// body definitions. Its defaults are the fleet's default model, and the only place those numbers
// are written: the parameters radius_m, v_max, a_min, a_max and b_max (scenes/params.hpp) start
// from them, and scenes/robot_model.hpp builds each robot's model from the parameters in force. No
// dependencies, so that the parameters can include it.
#pragma once

namespace multinav {

/// Every field's limits are those of the parameter of the same name (scenes/params.cpp, printed
/// in docs/scene-format.md), so a robot obeys exactly what the fleet's default obeys.
struct RobotModel {
  /// Disk radius [m].
  double radius_m = 0.5;
  /// Top speed [m/s]; speed saturates there (not a violation).
  double v_max = 0.3;
  /// Smallest planner acceleration [m/s^2], <= a_max.
  double a_min = 0.005;
  /// Largest planner acceleration [m/s^2].
  double a_max = 0.05;
  /// Largest braking deceleration (final stop, slowing down in coordination) [m/s^2].
  double b_max = 0.2;

  bool operator==(const RobotModel&) const = default;
};

}  // namespace multinav
