#include "planners/planner.hpp"

#include <array>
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
  std::unique_ptr<Planner> (*make)(const PlannerConfig&);
};

// For planners that need nothing from the configuration.
template <class P>
std::unique_ptr<Planner> make_plain(const PlannerConfig&) {
  return std::make_unique<P>();
}

// The registry; the first is the default planner (the best). Adding a planner = one file pair +
// one line here. What each one is: README and docs/planners.md; its parameter defaults: its own
// param_defaults().
const std::array kRegistry = {
    PlannerEntry{"nn", &make_nn_planner},
    PlannerEntry{"pfm", &make_plain<PfmPlanner>},
    PlannerEntry{"orca", &make_plain<OrcaPlanner>},
    PlannerEntry{"oracle", &make_plain<OraclePlanner>},
    PlannerEntry{"straight", &make_plain<StraightPlanner>},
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

Strategy strategy_in_force(std::optional<Strategy> asked, const Planner& planner) {
  return asked.value_or(planner.default_strategy());
}

std::string default_planner_name() {
  return std::string(kRegistry.front().name);
}

}  // namespace multinav
