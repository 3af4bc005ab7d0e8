// Approach 1's network (SPEC section 5): 2 inputs, 0..20 tanh hidden neurons, 2 outputs, one
// activation constant per layer, no biases; and the input/output encoding that lets weights in
// [0, 1] express "closer, more frontal obstacle -> turn away more and accelerate less".
//
// Forward pass (x1 = closeness, x2 = frontness, both in [0, 1]):
//   y_i = tanh(c1 * x_i)                       input layer, i = 1, 2
//   h_j = tanh(c2 * (v1j * y1 + v2j * y2))     hidden layer, present neurons only
//   o_k = tanh(c3 * sum_j wjk * h_j)           output layer, k = 1 (deviation), 2 (acceleration)
// With weights in [0, 1] every o_k is in [0, 1) and non-decreasing in both inputs.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <utility>

#include "planners/planner.hpp"
#include "scenes/params.hpp"
#include "scenes/robot_model.hpp"

namespace multinav {

inline constexpr int kMaxHiddenNeurons = 20;
/// Activation constants c1, c2, c3 lie in [kActivationMin, kActivationMax] (paper).
inline constexpr double kActivationMin = 0.1;
inline constexpr double kActivationMax = 15.0;

/// Range of the synaptic weights: the paper's [0, 1], or [-1, 1] (an option of ours, which lets a
/// network turn towards the obstacle side or speed up when an obstacle is close).
enum class WeightRange { unit, symmetric };
/// Every range with its name, as in network files and on the command line.
inline constexpr std::array<std::pair<WeightRange, std::string_view>, 2> kWeightRangeNames{{
    {WeightRange::unit, "0..1"},
    {WeightRange::symmetric, "-1..1"},
}};
double weight_min(WeightRange range);
double weight_max(WeightRange range);
/// "0..1" / "-1..1", as in network files and on the command line.
const char* weight_range_name(WeightRange range);
/// The range weight_range_name gives `name`, if any.
std::optional<WeightRange> parse_weight_range(std::string_view name);

/// One slot of the hidden layer; absent slots keep their weights (they are part of the genome) but
/// do not take part in the forward pass.
struct HiddenNeuron {
  bool present = false;
  /// Input -> hidden weights (from closeness, from frontness).
  double v1 = 0.0, v2 = 0.0;
  /// Hidden -> output weights (to deviation, to acceleration).
  double w1 = 0.0, w2 = 0.0;
};

struct Network {
  /// Activation constants of the input, hidden and output layers, each in [0.1, 15].
  std::array<double, 3> c{1.0, 1.0, 1.0};
  WeightRange weight_range = WeightRange::unit;
  std::array<HiddenNeuron, kMaxHiddenNeurons> hidden{};

  int hidden_count() const;
  /// Raw outputs (o1, o2) for inputs (x1, x2). Allocation-free.
  std::array<double, 2> forward(double x1, double x2) const;
};

/// The network's view of a decision: encoded inputs and the side the obstacle is on.
struct NnInputs {
  /// 1 - distance / D, clamped to [0, 1]; D = closeness_range_m(model, params).
  double closeness = 0.0;
  /// 1 - |angle| / 90 deg, clamped to [0, 1] (critical robots lie within 90 deg of the goal line).
  double frontness = 0.0;
  /// Sign given to the deviation: -1 (turn clockwise) when the obstacle is on the left or dead
  /// ahead (angle >= 0: keep to the right, like the potential field's rule), +1 when it is on the
  /// right. Mirror symmetry: the network itself only sees |angle|.
  double turn_sign = -1.0;
};

// The network is trained and run in the deciding robot's own units: closeness scales with its
// own top speed, the acceleration output with its own [a_min, a_max] (docs/training.md). A
// uniform fleet sees exactly the inputs and outputs it always did.

/// D of the closeness input: d_min + 2 v_max horizon with the deciding robot's v_max, the farthest
/// a critical robot of its own speed can be (two robots closing at top speed over the look-ahead
/// and ending d_min apart), so closeness spans [0, 1] over every critical situation.
double closeness_range_m(const RobotModel& model, const Params& params);

NnInputs encode_inputs(double distance_m, double angle_rad, const RobotModel& model,
                       const Params& params);

/// Maps raw outputs to a command, with the deciding robot's own limits:
///   deviation = turn_sign * theta_max * clamp(o1, -1, 1)   (then clamped to +-theta_max)
///   accel     = a_max - (a_max - a_min) * clamp(o2, 0, 1)  (a larger output brakes more)
PlanCommand decode_outputs(const std::array<double, 2>& outputs, double turn_sign,
                           const RobotModel& model, const Params& params);

/// Inputs -> forward pass -> command: what the `nn` planner answers.
PlanCommand network_decision(const Network& net, double distance_m, double angle_rad,
                             const RobotModel& model, const Params& params);

}  // namespace multinav
