#include "coordination/run.hpp"

#include "coordination/simulation.hpp"

namespace multinav {

// The run loop is the step API's (coordination/simulation.cpp), one interval per step.
RunResult run_scene(const Scene& scene, const Params& params, const Planner& planner,
                    const RunOptions& options) {
  Simulation simulation(scene, params, planner, options);
  while (!simulation.done()) simulation.step();
  return simulation.finish();
}

}  // namespace multinav
