#include "planners/planner.hpp"

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "planners/nn_planner.hpp"
#include "planners/oracle_planner.hpp"
#include "planners/orca_planner.hpp"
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
    PlannerEntry{"orca", "ORCA velocity obstacles, van den Berg et al. 2011 (baseline; dt_s 0.2)",
                 [](const PlannerConfig&) -> std::unique_ptr<Planner> {
                   return std::make_unique<OrcaPlanner>();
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

Params planner_preset_params(Preset preset, const Planner& planner) {
  Params params = preset_params(preset);
  for (const ParamDefault& d : planner.param_defaults()) {
    const nlohmann::json value =
        nlohmann::json::parse(d.json_value, nullptr, /*allow_exceptions=*/false);
    const std::string problem = value.is_discarded()
                                    ? std::string("not JSON: ") + std::string(d.json_value)
                                    : apply_param(params, d.name, value);
    if (!problem.empty()) {
      throw std::invalid_argument("planner " + std::string(planner.name()) + " declares " +
                                  std::string(d.name) + ": " + problem);
    }
  }
  return params;
}

std::string default_planner_name() {
  return std::string(kRegistry.front().name);
}

}  // namespace multinav
