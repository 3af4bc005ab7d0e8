// Planner `nn` (SPEC 5): the GA-tuned network. Stateless and thread-safe: plan() is a forward pass.
#pragma once

#include <memory>
#include <string>

#include "planners/nn_file.hpp"
#include "planners/planner.hpp"

namespace multinav {

class NnPlanner : public Planner {
 public:
  explicit NnPlanner(const Network& net) : net_(net) {}
  std::string_view name() const override { return "nn"; }
  PlanCommand plan(const PlanRequest& request) const override;
  const Network& network() const { return net_; }

 private:
  Network net_;
};

/// The `nn` planner from config.net_path, or from the embedded default network when it is empty.
/// Throws std::invalid_argument naming the file and field for a bad network file, or when no
/// default network was built in.
std::unique_ptr<Planner> make_nn_planner(const PlannerConfig& config);

}  // namespace multinav
