// Issue 29: the run-cost estimate (coordination/cost.hpp) is an upper bound of what a run costs.
// A property test over random admissible scenes and every planner runs the built `multinav` in a
// child process and compares its measured peak memory (getrusage's ru_maxrss of the child, so no
// timing is involved) and its report's size with the estimate made from the same scene.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordination/cost.hpp"
#include "coordination/studies/experiment.hpp"
#include "planners/planner.hpp"
#include "process_util.hpp"
#include "scenes/foundation/rng.hpp"
#include "scenes/scene.hpp"

namespace multinav::test {
namespace {

const std::string kExe = MULTINAV_EXE;

struct Measured {
  int status = -1;
  std::uint64_t peak_bytes = 0;
  std::string err;
};

/// Runs `argv` and returns its exit status and peak resident memory (the child's own).
Measured measure(const std::vector<std::string>& argv, const fs::path& capture) {
  const std::string out = (capture / "out.txt").string(), err = (capture / "err.txt").string();
  const pid_t pid = spawn(argv, out, err);
  int wstatus = 0;
  struct rusage usage {};
  while (::wait4(pid, &wstatus, 0, &usage) < 0) {
    if (errno != EINTR) throw std::runtime_error("wait4 failed");
  }
  Measured m;
  m.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  m.peak_bytes = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // kilobytes on Linux
  m.err = read_all(err);
  return m;
}

/// A random admissible scene: 2 to 120 robots, from the paper's density to four times as dense.
Scene random_admissible_scene(std::uint64_t seed) {
  Rng rng(seed);
  RandomSceneDef def;
  def.robots = 2 + static_cast<int>(rng.below(119));
  def.seed = seed;
  const double side = 19.95 * std::sqrt(def.robots / 8.0) / (1.0 + rng.uniform01());
  def.arena_w = def.arena_h = side;
  return random_scene(def, preset_params(Preset::safe));
}

// Every planner, twice, on random scenes (ORCA's 0.2 s decision period makes the most decisions):
// peak memory and report size stay under the estimate.
TEST(CostBound, EstimateBoundsMeasuredMemoryAndReportSize) {
  ProcessTempDir tmp;
  const std::vector<std::string> planners = planner_names();
  ASSERT_FALSE(planners.empty());
  int checked = 0;
  std::uint64_t most_decisions = 0;
  for (std::uint64_t k = 0; k < 2 * planners.size(); ++k) {
    const std::string& planner = planners[k % planners.size()];
    Scene scene = random_admissible_scene(1000 + k);
    scene.params["time_limit_s"] = 40;
    const std::string scene_path = tmp / ("scene" + std::to_string(k) + ".json");
    write_all(scene_path, format_scene(scene));
    const std::string report = tmp / ("r" + std::to_string(k) + ".json");
    SCOPED_TRACE(planner + " on " + std::to_string(scene.robots.size()) + " robots, seed " +
                 std::to_string(1000 + k));

    const std::unique_ptr<Planner> p = make_planner(planner, {});
    const Params params = params_in_force(scene, scene_path, Preset::safe, p.get(), {});
    const RunCost cost = estimate_run_cost(scene, params, RunCostOptions{});

    const Measured m = measure({kExe, "run", scene_path, "--planner", planner, "--quiet",
                                "--threads", "1", "--report", report},
                               tmp.path());
    ASSERT_TRUE(m.status == 0 || m.status == 1) << m.err;
    const std::uint64_t report_bytes = fs::file_size(report);
    EXPECT_LE(m.peak_bytes, cost.memory_bytes);
    EXPECT_LE(report_bytes, cost.report_bytes);
    const nlohmann::json j = nlohmann::json::parse(read_all(report));
    EXPECT_LE(j["decisions"].size(), cost.decisions);
    EXPECT_LE(j["contacts"].size(), cost.contacts);
    most_decisions = std::max<std::uint64_t>(most_decisions, j["decisions"].size());
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(2 * planners.size()));
  EXPECT_GT(most_decisions, 1000u) << "no run made enough decisions to test their share";
}

}  // namespace
}  // namespace multinav::test
