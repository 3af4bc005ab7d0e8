// Runs a built-in scene through the installed multinav::core and prints the verdict: exit 0 when
// it was collision-free and every robot arrived (the `multinav run` convention).
#include <cstdio>
#include <memory>

#include <multinav/coordination/run.hpp>
#include <multinav/planners/planner.hpp>
#include <multinav/scenes/scene.hpp>

int main(int argc, char** argv) {
  const char* name = argc > 1 ? argv[1] : "crossing";
  const multinav::Scene scene = multinav::builtin_scene(name);
  multinav::Params params = multinav::resolve_params(scene, multinav::Preset::safe, name);
  multinav::validate_scene(scene, params, name);
  const std::unique_ptr<multinav::Planner> planner = multinav::make_planner("pfm");
  const multinav::RunResult result =
      multinav::run_scene(scene, params, *planner, multinav::RunOptions{});
  std::printf("%s: %zu robots, collision-free %s, all reached %s, T = %.2f s\n", name,
              result.robots.size(), result.collision_free ? "yes" : "no",
              result.all_reached ? "yes" : "no", result.total_travel_time_s);
  return result.collision_free && result.all_reached ? 0 : 1;
}
