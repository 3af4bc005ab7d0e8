// The one interface every planner implements (OMPL-style: small, stateless, parameters declared).
// A planner sees a read-only snapshot and returns a command; it never moves anything itself.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/robot_state.hpp"
#include "scenes/arena.hpp"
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
  /// Indices of the other robots near enough to matter (from the spatial index, never all pairs):
  /// every robot within neighbor_radius(params) (engine/critical.hpp), parked ones included.
  std::span<const int> neighbors;
  /// The interval being planned (a seed for planners that randomise, e.g. ORCA's program order).
  int interval = 0;
  /// The arena (walls on all four sides; sides 0: unknown, no walls).
  Arena arena;
};

/// A planner's answer (SPEC section 4).
struct PlanCommand {
  /// New heading relative to the goal line [rad], in [-theta_max, theta_max], + counter-clockwise.
  double deviation_rad = 0.0;
  /// Acceleration over the interval [m/s^2], in [a_min, a_max] ([-b_max, a_max] for a planner
  /// whose traits say it may brake).
  double accel = 0.0;
};

/// Strategy 1: both robots of a conflict follow their planners (zero coordination).
/// Strategy 2: the one with the smaller |deviation| keeps its plan, the other yields its heading
/// to partial coordination (SPEC 7).
enum class Strategy { one = 1, two = 2 };

/// How coordination treats a planner (all false: the paper's planners, SPEC 3-4).
struct PlannerTraits {
  /// Ask the planner every interval for every moving robot outside final approach, not only for
  /// robots with a critical robot: a velocity-obstacle planner keeps its guarantees only when
  /// every robot applies its constraints at every decision [ours].
  bool plans_every_interval = false;
  /// The planner may answer down to -b_max (SPEC 0 lets coordination brake; a velocity planner
  /// must be able to slow down) [ours].
  bool may_brake = false;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  /// Must be thread-safe and deterministic: the same request gives the same command.
  virtual PlanCommand plan(const PlanRequest& request) const = 0;
  virtual PlannerTraits traits() const { return {}; }
  /// Parameter defaults this planner needs over the preset's (e.g. ORCA's short decision period);
  /// a scene's params and --param still override them (planner_preset_params below).
  virtual std::span<const ParamDefault> param_defaults() const { return {}; }
  /// The strategy this planner runs with unless a strategy is asked for (strategy_in_force
  /// below): Strategy 2 for the paper's planners, which rely on coordination; Strategy 1 for a
  /// planner that avoids reciprocally by itself (ORCA), which Strategy 2 would only fight.
  virtual Strategy default_strategy() const { return Strategy::two; }
};

/// The strategy a run uses: the one asked for, else the planner's own default.
Strategy strategy_in_force(std::optional<Strategy> asked, const Planner& planner);

/// The defaults a run starts from: the preset's, then the planner's declared defaults over them.
/// Throws std::invalid_argument when a declared default is not a valid parameter value.
Params planner_preset_params(Preset preset, const Planner& planner);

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
