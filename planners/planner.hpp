// The one interface every planner implements (OMPL-style: small, stateless, parameters declared).
// A planner sees a read-only snapshot and returns a command; it never moves anything itself.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/robot_state.hpp"
#include "scenes/params.hpp"

namespace multinav {

/// What a planner is asked when robot `self` has a critical robot (SPEC section 4).
struct PlanRequest {
  const Params& params;
  /// The frozen snapshot of every robot in the interval.
  std::span<const RobotView> robots;
  /// Index (into robots) of the planning robot.
  int self = -1;
  /// Index (into robots) of its most critical robot.
  int critical = -1;
  /// Paper input 1: |p_critical - p_self| [m].
  double distance_m = 0.0;
  /// Paper input 2: signed angle from self's goal line to the line self -> critical [rad],
  /// in (-pi, pi], positive counter-clockwise.
  double angle_rad = 0.0;
  /// Indices of the other robots near enough to matter (from the spatial index, never all pairs).
  std::span<const int> neighbors;
};

/// A planner's answer (SPEC section 4).
struct PlanCommand {
  /// New heading relative to the goal line [rad], in [-theta_max, theta_max], + counter-clockwise.
  double deviation_rad = 0.0;
  /// Acceleration over the interval [m/s^2], in [a_min, a_max].
  double accel = 0.0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  /// Must be thread-safe and deterministic: the same request gives the same command.
  virtual PlanCommand plan(const PlanRequest& request) const = 0;
};

/// Options a planner may need when it is made (e.g. the network file of `nn`).
struct PlannerConfig {
  /// Network file for `nn`; empty: the network shipped with multinav.
  std::string net_path;
};

/// Makes a planner by name (see the registry in planner.cpp). Throws std::invalid_argument naming
/// the planner and the available ones, or the problem with its configuration.
std::unique_ptr<Planner> make_planner(std::string_view name, const PlannerConfig& config = {});

/// Registered planner names, best first.
std::vector<std::string> planner_names();

/// The planner `multinav run` uses by default: the best one available.
std::string default_planner_name();

}  // namespace multinav
