#include "coordination/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "coordination/robot_lifecycle.hpp"
#include "coordination/route.hpp"
#include "coordination/step_aside.hpp"
#include "scenes/foundation/cpu_time.hpp"
#include "scenes/foundation/parallel.hpp"

namespace multinav {

struct Simulation::Impl {
  Impl(const Scene& scene, const Params& p, const Planner& planner, const RunOptions& o)
      : params(p),
        options(o),
        n(static_cast<int>(scene.robots.size())),
        context{params,
                planner,
                options.strategy,
                0,
                scene.arena(),
                [this](const PlanRequest& request, const PlanCommand& command) {
                  ++result.planner_calls;
                  if (options.observer) options.observer(request, command);
                }} {
    result.robots.resize(n);
    robots.resize(n);
    std::vector<Vec2> starts(n);
    const std::vector<RobotModel> models = robot_models(scene, params, scene.name);
    for (int i = 0; i < n; ++i) {
      const RobotSpec& spec = scene.robots[i];
      robots[i].id = spec.id;
      robots[i].model = models[i];
      robots[i].state = {spec.start, wrap_angle(deg_to_rad(spec.heading_deg)), spec.speed};
      robots[i].goal = spec.goal;
      starts[i] = spec.start;
      RobotResult& r = result.robots[i];
      r.id = spec.id;
      r.model = models[i];
      r.straight_line_time_s =
          straight_line_time((spec.goal - spec.start).norm(), spec.speed, models[i]);
      result.straight_line_time_sum_s += r.straight_line_time_s;
      if (options.path_every_s > 0.0) {
        r.path.push_back(
            {0.0, spec.start.x(), spec.start.y(), rad_to_deg(robots[i].state.heading)});
      }
    }
    // One pool for the whole run: its workers wait between intervals. Box2D's sub-steps use it
    // too, to compute the plans' targets ahead.
    result.threads = std::min(resolve_threads(options.threads), std::max(1, n));
    if (result.threads > 1) pool = std::make_unique<ThreadPool>(result.threads);
    context.pool = pool.get();
    executor = options.box2d
                   ? make_box2d_executor(scene.arena(), starts, models, params, pool.get())
                   : make_analytic_executor(scene.arena(), starts, models, params);
    memory.resize(n);
    crowd = StepAside(robots);
    arrival.assign(n, -1.0);
    paths.resize(n);
    recording.assign(n, 1);
    blockers.assign(n, -1);
    progress.emplace(robots, 0.0, ProgressRule::of(params));
  }

  bool done() const {
    return finished || result.stopped || parked >= n || !(t < params.time_limit_s - 1e-9);
  }

  void step() {
    if (done()) return;
    if (options.stop && options.stop()) {
      result.stopped = true;
      return;
    }
    const int k = result.intervals_run;
    context.interval = k;
    const double cpu0 = thread_cpu_seconds();
    const double workers0 = pool ? pool->worker_cpu_seconds() : 0.0;
    crowd.update(robots, k == 0 ? 0.0 : params.dt_s, params, context.arena);
    // A robot that stepped aside from its home has not arrived (yet); one that stands on it at
    // rest has (it parks now).
    for (int i = 0; i < n; ++i) {
      const bool home = crowd.at_home(i, robots[i]);
      if (arrival[i] >= 0.0 && !home) {
        arrival[i] = -1.0;
        --parked;
      } else if (arrival[i] < 0.0 && home) {
        arrival[i] = t;
        ++parked;
      }
    }
    routes.update(robots, params, context.arena);
    const std::span<const RobotPlan> plans = plan_interval(
        context, robots, memory, options.record_decisions ? &result.decisions : nullptr, workspace);
    result.planning_cpu_s += thread_cpu_seconds() - cpu0;
    if (pool) result.planning_cpu_s += pool->worker_cpu_seconds() - workers0;
    for (int i = 0; i < n; ++i) {
      paths[i] = plans[i].path;
      result.robots[i].violations += plans[i].violations;
      recording[i] = robots[i].phase != RobotPhase::parked;
    }
    const double duration = std::min(params.dt_s, params.time_limit_s - t);
    const double t0 = t;
    // Each path makes room for the whole interval at its first sample. Grown when full, every
    // path grew at the same sample, and with 8 samples per interval that was the interval's
    // last: with a pool the samples are taken while Box2D steps on, except the last, which holds
    // up the next interval (at 1000 robots 27-35 ms per 60 s run, measured).
    const auto room =
        static_cast<std::size_t>(executor->max_samples(duration, options.path_every_s));
    bool first_sample = true;
    executor->execute(paths, t0, duration, options.path_every_s,
                      [&](double ts, std::span<const Vec2> positions) {
                        for (int i = 0; i < n; ++i) {
                          if (!recording[i]) continue;
                          std::vector<PathSample>& path = result.robots[i].path;
                          if (first_sample && path.capacity() - path.size() < room) {
                            path.reserve(std::max(2 * path.capacity(), path.size() + room));
                          }
                          const Vec2& p = positions[i];
                          const double heading = paths[i].state_at(ts - t0).heading;
                          path.push_back({ts, p.x(), p.y(), rad_to_deg(heading)});
                        }
                        first_sample = false;
                      });
    for (int i = 0; i < n; ++i) {
      if (finish_interval(robots[i], memory[i], plans[i], executor->position(i), duration) &&
          crowd.at_home(i, robots[i])) {
        arrival[i] = t0 + plans[i].path.duration();
        ++parked;
      }
    }
    t = t0 + duration;
    result.intervals_run = k + 1;
    for (int i = 0; i < n; ++i) blockers[i] = blocker_of(plans[i]);
    progress->observe(t, robots, blockers);
  }

  RunResult finish() {
    finished = true;
    result.end_time_s = t;
    result.all_reached = parked == n;
    for (int i = 0; i < n; ++i) {
      RobotResult& r = result.robots[i];
      r.reached = arrival[i] >= 0.0;
      r.travel_time_s = r.reached ? arrival[i] : t;
      r.intervals = static_cast<int>(std::floor(r.travel_time_s / params.dt_s + 1e-9));
      r.t_rem_s = std::max(0.0, r.travel_time_s - r.intervals * params.dt_s);
      result.total_travel_time_s += r.travel_time_s;
    }
    result.contacts = executor->contacts();
    // Every contact counts, also those past kMaxRecordedContacts (not listed).
    const ContactCounts& counts = executor->contact_log().counts();
    const auto as_int = [](long long n) {
      return static_cast<int>(std::min<long long>(n, std::numeric_limits<int>::max()));
    };
    result.robot_contacts = as_int(counts.robot);
    result.wall_contacts = as_int(counts.wall);
    // A wall is as solid as a robot: touching it is a collision too (SPEC 8 counts robot-robot
    // contacts only) [ours].
    result.collision_free = result.robot_contacts == 0 && result.wall_contacts == 0;
    result.max_tracking_error_m = executor->max_tracking_error_m();
    result.closest = executor->closest_pair();
    result.min_clearance_m = result.closest.distance;
    result.physics_cpu_s = executor->cpu_seconds();
    result.stuck = progress->stuck_robots();
    return std::move(result);
  }

  const Params params;
  const RunOptions options;
  const int n;
  RunResult result;
  Snapshot robots;
  // Before the executor, which uses it: destroyed after it.
  std::unique_ptr<ThreadPool> pool;
  std::unique_ptr<Executor> executor;
  std::vector<RobotMemory> memory;
  std::vector<double> arrival;
  std::vector<Trajectory> paths;
  std::vector<char> recording;
  std::vector<int> blockers;
  std::optional<ProgressMonitor> progress;
  IntervalContext context;
  // Kept between intervals so planning reuses its buffers' capacity.
  IntervalWorkspace workspace;
  RoutePlanner routes;
  // Homes, progress and stepping aside in crowds.
  StepAside crowd;
  double t = 0.0;
  int parked = 0;
  bool finished = false;
};

Simulation::Simulation(const Scene& scene, const Params& params, const Planner& planner,
                       const RunOptions& options)
    : impl_(std::make_unique<Impl>(scene, params, planner, options)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

bool Simulation::done() const {
  return impl_->done();
}
void Simulation::step() {
  impl_->step();
}
double Simulation::time_s() const {
  return impl_->t;
}
int Simulation::intervals_run() const {
  return impl_->result.intervals_run;
}
const Snapshot& Simulation::robots() const {
  return impl_->robots;
}
const std::vector<Decision>& Simulation::decisions() const {
  return impl_->result.decisions;
}
const std::vector<ContactEvent>& Simulation::contacts() const {
  return impl_->executor->contacts();
}
const ProgressMonitor& Simulation::progress() const {
  return *impl_->progress;
}
RunResult Simulation::finish() {
  return impl_->finish();
}

}  // namespace multinav
