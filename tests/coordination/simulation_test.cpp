// The step API (issue 12): stepping a Simulation gives run_scene's result, its state between
// intervals is observable, and it takes a planner that is not in the registry.
#include "coordination/simulation.hpp"

#include <gtest/gtest.h>

#include "planners/planner.hpp"

namespace multinav {
namespace {

/// Not registered: drives straight at full acceleration (as `straight` does).
class OwnStraight final : public Planner {
 public:
  std::string_view name() const override { return "own-straight"; }
  PlanCommand plan(const PlanRequest& request) const override {
    ++calls;
    return {0.0, request.params.a_max};
  }
  mutable int calls = 0;
};

Params params_for(const Scene& scene) {
  Params params = resolve_params(scene, Preset::safe, scene.name);
  validate_scene(scene, params, scene.name);
  return params;
}

TEST(SimulationTest, SteppingEqualsRunScene) {
  const Scene scene = builtin_scene("paper-1");
  const Params params = params_for(scene);
  const auto planner = make_planner("pfm");
  const RunResult whole = run_scene(scene, params, *planner, RunOptions{});

  Simulation sim(scene, params, *planner);
  int steps = 0;
  double last_t = 0.0;
  while (!sim.done()) {
    sim.step();
    ++steps;
    EXPECT_EQ(sim.intervals_run(), steps);
    EXPECT_GT(sim.time_s(), last_t);
    last_t = sim.time_s();
    EXPECT_EQ(sim.robots().size(), scene.robots.size());
  }
  EXPECT_FALSE(sim.decisions().empty());
  const RunResult stepped = sim.finish();
  EXPECT_TRUE(sim.done());
  EXPECT_EQ(stepped.intervals_run, whole.intervals_run);
  EXPECT_EQ(stepped.total_travel_time_s, whole.total_travel_time_s);
  EXPECT_EQ(stepped.decisions.size(), whole.decisions.size());
  ASSERT_EQ(stepped.robots.size(), whole.robots.size());
  for (std::size_t i = 0; i < whole.robots.size(); ++i) {
    EXPECT_EQ(stepped.robots[i].travel_time_s, whole.robots[i].travel_time_s);
    ASSERT_EQ(stepped.robots[i].path.size(), whole.robots[i].path.size());
    EXPECT_EQ(stepped.robots[i].path.back().x, whole.robots[i].path.back().x);
  }
}

TEST(SimulationTest, ContactsAreVisibleBetweenSteps) {
  const Scene scene = builtin_scene("head-on");
  const Params params = params_for(scene);
  OwnStraight planner;
  RunOptions options;
  options.strategy = Strategy::one;
  Simulation sim(scene, params, planner, options);
  while (!sim.done() && sim.contacts().empty()) sim.step();
  EXPECT_FALSE(sim.contacts().empty()) << "head-on straight robots must touch";
  EXPECT_GT(planner.calls, 0);
  const auto registered = make_planner("straight");
  const RunResult theirs = run_scene(scene, params, *registered, options);
  while (!sim.done()) sim.step();
  const RunResult ours = sim.finish();
  EXPECT_EQ(ours.robot_contacts, theirs.robot_contacts);
  EXPECT_EQ(ours.total_travel_time_s, theirs.total_travel_time_s);
}

}  // namespace
}  // namespace multinav
