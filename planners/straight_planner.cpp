#include "planners/straight_planner.hpp"

namespace multinav {

PlanCommand StraightPlanner::plan(const PlanRequest& request) const {
  return {0.0, request.robots[request.self].model.a_max};
}

}  // namespace multinav
