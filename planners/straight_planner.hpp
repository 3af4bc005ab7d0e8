// The baseline: always heads for the goal at full acceleration, whatever is in the way. It shows
// what happens without avoidance (contacts are expected).
#pragma once

#include "planners/planner.hpp"

namespace multinav {

class StraightPlanner final : public Planner {
 public:
  std::string_view name() const override { return "straight"; }
  PlanCommand plan(const PlanRequest& request) const override;
};

}  // namespace multinav
