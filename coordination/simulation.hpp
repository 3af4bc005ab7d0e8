// The step API (issue 12): a run advanced one planning interval at a time, so a program (or the
// Python module) can look at the robots, decisions and contacts between intervals. run_scene is a
// loop over it: `while (!sim.done()) sim.step(); return sim.finish();`.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "coordination/run.hpp"

namespace multinav {

class Simulation {
 public:
  /// A run of a validated scene with the parameters in force. `planner` is any Planner (a
  /// registered one or the caller's own) and must outlive the Simulation; scene and params are
  /// copied.
  Simulation(const Scene& scene, const Params& params, const Planner& planner,
             const RunOptions& options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// True when every robot is parked or the time limit is reached (or after finish()).
  bool done() const;
  /// Plans the next interval and executes it (dt_s, or up to the time limit). No-op when done().
  void step();

  /// Simulated time at the end of the last interval [s] and intervals run so far.
  double time_s() const;
  int intervals_run() const;
  /// The robots as the next interval's planners will see them (positions from the executor).
  const Snapshot& robots() const;
  /// Every decision so far (when options.record_decisions), robot indices as in the scene.
  const std::vector<Decision>& decisions() const;
  /// Every contact so far (robot indices; b = ContactEvent::kWall for walls).
  const std::vector<ContactEvent>& contacts() const;
  /// Which robots are stuck, since when and behind whom, as of time_s() (fed after every
  /// interval; the rule is ProgressRule::of(params)).
  const ProgressMonitor& progress() const;

  /// Ends the run: the result exactly as run_scene returns it (travel times of robots that have
  /// not arrived count up to time_s()). The Simulation is done() afterwards.
  RunResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace multinav
