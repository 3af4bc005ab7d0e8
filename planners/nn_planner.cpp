#include "planners/nn_planner.hpp"

#include <stdexcept>

namespace multinav {

PlanCommand NnPlanner::plan(const PlanRequest& request) const {
  return network_decision(net_, request.distance_m, request.angle_rad,
                          request.robots[request.self].model, request.params);
}

std::unique_ptr<Planner> make_nn_planner(const PlannerConfig& config) {
  if (!config.net_path.empty()) {
    return std::make_unique<NnPlanner>(load_network_file(config.net_path).net);
  }
  const std::string_view text = default_network_text();
  if (text.empty()) {
    throw std::invalid_argument(
        "planner nn: this build has no default network (planners/networks/default.json); "
        "give one with --net");
  }
  return std::make_unique<NnPlanner>(
      parse_network_file(std::string(text), "built-in network (planners/networks/default.json)")
          .net);
}

}  // namespace multinav
