#include "planners/planner.hpp"

#include <array>
#include <functional>
#include <stdexcept>

#include "planners/nn_planner.hpp"
#include "planners/oracle_planner.hpp"
#include "planners/pfm_planner.hpp"
#include "planners/straight_planner.hpp"

namespace multinav {
namespace {

struct PlannerEntry {
  std::string_view name;
  std::string_view summary;
  std::unique_ptr<Planner> (*make)(const PlannerConfig&);
};

// The registry, best planner first. Adding a planner = one file pair + one line here.
// Slot for the GA-tuned neural network (issue 3): {"nn", ...} goes first.
const std::array kRegistry = {
    PlannerEntry{"nn", "GA-tuned neural network (Approach 1; --net FILE, default: the shipped one)",
                 [](const PlannerConfig& c) { return make_nn_planner(c); }},
    PlannerEntry{"pfm", "Ge-Cui potential field (Approach 2)",
                 [](const PlannerConfig&) -> std::unique_ptr<Planner> {
                   return std::make_unique<PfmPlanner>();
                 }},
    PlannerEntry{"oracle", "grid search teacher of the network (SPEC 5; ignores walls)",
                 [](const PlannerConfig&) -> std::unique_ptr<Planner> {
                   return std::make_unique<OraclePlanner>();
                 }},
    PlannerEntry{"straight", "heads for the goal at full acceleration (no avoidance)",
                 [](const PlannerConfig&) -> std::unique_ptr<Planner> {
                   return std::make_unique<StraightPlanner>();
                 }},
};

}  // namespace

std::unique_ptr<Planner> make_planner(std::string_view name, const PlannerConfig& config) {
  for (const PlannerEntry& entry : kRegistry) {
    if (entry.name == name) return entry.make(config);
  }
  std::string known;
  for (const PlannerEntry& entry : kRegistry)
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  throw std::invalid_argument("unknown planner '" + std::string(name) + "' (available: " + known +
                              ")");
}

std::vector<std::string> planner_names() {
  std::vector<std::string> names;
  for (const PlannerEntry& entry : kRegistry) names.emplace_back(entry.name);
  return names;
}

std::string default_planner_name() {
  return std::string(kRegistry.front().name);
}

}  // namespace multinav
