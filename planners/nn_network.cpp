#include "planners/nn_network.hpp"

#include <algorithm>
#include <cmath>

#include "scenes/foundation/geometry.hpp"

namespace multinav {

double weight_min(WeightRange range) {
  return range == WeightRange::unit ? 0.0 : -1.0;
}
double weight_max(WeightRange) {
  return 1.0;
}
const char* weight_range_name(WeightRange range) {
  for (const auto& [r, name] : kWeightRangeNames) {
    if (r == range) return name.data();  // the names are literals, so NUL-terminated
  }
  return "?";
}

std::optional<WeightRange> parse_weight_range(std::string_view name) {
  for (const auto& [range, text] : kWeightRangeNames) {
    if (text == name) return range;
  }
  return std::nullopt;
}

int Network::hidden_count() const {
  int n = 0;
  for (const HiddenNeuron& h : hidden) n += h.present ? 1 : 0;
  return n;
}

std::array<double, 2> Network::forward(double x1, double x2) const {
  const double y1 = std::tanh(c[0] * x1);
  const double y2 = std::tanh(c[0] * x2);
  double s1 = 0.0, s2 = 0.0;
  for (const HiddenNeuron& n : hidden) {
    if (!n.present) continue;
    const double h = std::tanh(c[1] * (n.v1 * y1 + n.v2 * y2));
    s1 += n.w1 * h;
    s2 += n.w2 * h;
  }
  return {std::tanh(c[2] * s1), std::tanh(c[2] * s2)};
}

double closeness_range_m(const RobotModel& model, const Params& params) {
  return params.d_min_m + 2.0 * model.v_max * params.horizon_s;
}

NnInputs encode_inputs(double distance_m, double angle_rad, const RobotModel& model,
                       const Params& params) {
  NnInputs in;
  in.closeness = std::clamp(1.0 - distance_m / closeness_range_m(model, params), 0.0, 1.0);
  in.frontness = std::clamp(1.0 - std::abs(angle_rad) / (0.5 * kPi), 0.0, 1.0);
  in.turn_sign = angle_rad >= 0.0 ? -1.0 : 1.0;
  return in;
}

PlanCommand decode_outputs(const std::array<double, 2>& outputs, double turn_sign,
                           const RobotModel& model, const Params& params) {
  const double theta_max = params.theta_max_rad();
  PlanCommand cmd;
  cmd.deviation_rad =
      std::clamp(turn_sign * theta_max * std::clamp(outputs[0], -1.0, 1.0), -theta_max, theta_max);
  cmd.accel = model.a_max - (model.a_max - model.a_min) * std::clamp(outputs[1], 0.0, 1.0);
  return cmd;
}

PlanCommand network_decision(const Network& net, double distance_m, double angle_rad,
                             const RobotModel& model, const Params& params) {
  const NnInputs in = encode_inputs(distance_m, angle_rad, model, params);
  return decode_outputs(net.forward(in.closeness, in.frontness), in.turn_sign, model, params);
}

}  // namespace multinav
